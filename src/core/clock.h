// The simulated clock. No algorithm reads the wall clock: time is advanced by the runner in
// whole ticks, so a run is reproducible. Time is kept as an integer count of microseconds to
// avoid drift from summing floating-point steps.
#pragma once

#include <cstdint>

namespace interceptor {

class SimClock {
 public:
  static constexpr std::int64_t kMicrosPerSecond = 1'000'000;

  // Advances by dt [s], rounded to the microsecond.
  void Advance(double dt);
  void AdvanceMicros(std::int64_t dt_us) { now_us_ += dt_us; }
  void Reset(std::int64_t t_us = 0) { now_us_ = t_us; }

  double now() const { return static_cast<double>(now_us_) / kMicrosPerSecond; }  // [s]
  std::int64_t now_us() const { return now_us_; }

  // True once every `period` seconds, at the tick on or after each multiple of it.
  // `last_us` is the caller's memory of the last firing.
  bool Due(double period, std::int64_t& last_us) const;

 private:
  std::int64_t now_us_ = 0;
};

std::int64_t SecondsToMicros(double s);
// A time as the clock keeps it, to the microsecond: what the run record prints (the simulator's
// own float sum of its steps reads 54.64400000002082 where the clock says 54.644).
double OnTheClock(double s);

// The CPU time this process has used so far, all its threads together [s]: what the run records
// print beside their wall time (never read by an algorithm).
double ProcessCpuSeconds();

}  // namespace interceptor
