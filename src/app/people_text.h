// Numbers printed for people, rounded to what they mean: "0.65x", "66.7 %", "12.3", and "n/a"
// where there is no value (NaN, or a ratio of nothing), never "0.6666666666666666" or "nan %"
// (tests/app/people_text_test.cc). The JSON outputs keep full precision.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace interceptor {

// v to `decimals` places; "n/a" when v is not finite.
std::string Fixed(double v, int decimals);
// A ratio (0-1, or JSON null for none) as a percentage to 0.1: "66.7 %", or "n/a".
std::string Percent(const nlohmann::json& ratio);
// A real-time factor: two places below 10 ("0.65x"), one from there ("59.5x").
std::string Factor(double v);

}  // namespace interceptor
