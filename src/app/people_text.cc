#include "app/people_text.h"

#include <cmath>
#include <cstdio>

namespace interceptor {

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string Percent(const nlohmann::json& ratio) {
  if (!ratio.is_number()) return "n/a";
  const double v = ratio.get<double>();
  return std::isfinite(v) ? Fixed(100 * v, 1) + " %" : "n/a";
}

std::string Factor(double v) { return std::isfinite(v) ? Fixed(v, std::fabs(v) >= 10 ? 1 : 2) + "x" : "n/a"; }

}  // namespace interceptor
