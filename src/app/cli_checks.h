// The checks every command's options share, so that an option is never silently ignored or
// wrapped: a bad value exits 2 naming the option (tests/app/cli_test.cmake).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

namespace interceptor {

// A seed: an integer in [0, 2^53], the range a run record (JSON) keeps exactly and a resume reads.
inline CLI::Validator SeedCheck() { return CLI::Range(0LL, 1LL << 53); }

// A DDS domain id: 0 to 232, the ids whose RTPS ports (7400 + 250 x id + offsets) fit in 16 bits.
inline CLI::Validator DomainCheck() { return CLI::Range(0, 232); }

// A number of seconds: finite, above 0 and at most `max_s` (NaN, 0 and negative refused).
inline CLI::Validator SecondsCheck(double max_s, const std::string& what = "a time") {
  char max_text[32];
  std::snprintf(max_text, sizeof max_text, "%g", max_s);
  const std::string limit = max_text;
  return CLI::Validator(
      [max_s, what, limit](std::string& text) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "not a number of seconds: " + text;
        } catch (const std::exception&) {
          return "not a number of seconds: " + text;
        }
        if (!std::isfinite(v) || v <= 0 || v > max_s)
          return what + " is above 0 and at most " + limit + " s, not " + text;
        return "";
      },
      "SECONDS in (0, " + limit + "]");
}

// A mission's duration: above 0 and at most a day.
inline CLI::Validator DurationCheck() { return SecondsCheck(86400, "a duration"); }

}  // namespace interceptor
