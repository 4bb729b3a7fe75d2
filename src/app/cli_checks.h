// The checks every command's options share, so that an option is never silently ignored or
// wrapped: a bad value exits 2 naming the option (tests/app/cli_test.cmake).
#pragma once

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace interceptor {

// A seed: an integer in [0, 2^53], the range a run record (JSON) keeps exactly and a resume reads.
inline CLI::Validator SeedCheck() { return CLI::Range(0LL, 1LL << 53); }

// A mission's duration: finite seconds above 0 and at most a day (NaN, 0 and negative refused).
inline CLI::Validator DurationCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "not a number of seconds: " + text;
        } catch (const std::exception&) {
          return "not a number of seconds: " + text;
        }
        if (!std::isfinite(v) || v <= 0 || v > 86400)
          return "a duration is above 0 and at most 86400 s (a day), not " + text;
        return "";
      },
      "SECONDS in (0, 86400]");
}

}  // namespace interceptor
