#include "core/clock.h"

#include <time.h>

#include <cmath>

namespace interceptor {

std::int64_t SecondsToMicros(double s) {
  return static_cast<std::int64_t>(std::llround(s * SimClock::kMicrosPerSecond));
}

double OnTheClock(double s) {
  return static_cast<double>(SecondsToMicros(s)) / static_cast<double>(SimClock::kMicrosPerSecond);
}

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void SimClock::Advance(double dt) { now_us_ += SecondsToMicros(dt); }

bool SimClock::Due(double period, std::int64_t& last_us) const {
  const std::int64_t period_us = SecondsToMicros(period);
  if (last_us < 0 || now_us_ - last_us >= period_us) {
    // Keep the phase: fire at multiples of the period, not at the tick that was late.
    last_us = last_us < 0 ? now_us_ : last_us + period_us * ((now_us_ - last_us) / period_us);
    return true;
  }
  return false;
}

}  // namespace interceptor
