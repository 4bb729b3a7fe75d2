// A switch read through its dropouts: one that went off for less than `dropout` seconds is still
// on. The ball rattling in the basket lifts off the switches for a tenth of a second at a time;
// read raw, they never stayed on long enough to confirm a grab. Tested in
// tests/mission/debounced_switch_test.cc.
#pragma once

#include <optional>

namespace interceptor {

class DebouncedSwitch {
 public:
  explicit DebouncedSwitch(double dropout_s) : dropout_s_(dropout_s) {}
  // Since when the switch has been on [s], through dropouts; nullopt while off.
  std::optional<double> Update(double t, bool on) {
    if (on) {
      if (!since_) since_ = t;
      last_on_ = t;
    } else if (since_ && t - last_on_ > dropout_s_) {
      since_.reset();
    }
    return since_;
  }

 private:
  double dropout_s_;
  std::optional<double> since_;
  double last_on_ = 0;
};

inline constexpr double kBasketSwitchDropout = 0.3;  // [s] the basket switches' dropouts bridged

}  // namespace interceptor
