// Order statistics for reports and campaigns.
#pragma once

#include <vector>

namespace interceptor {

// The q-quantile (0..1) of the values by linear interpolation between order statistics; NaN when
// there are none. Takes its argument by value: it sorts a copy.
double Percentile(std::vector<double> values, double q);

// The Wilson score interval of a proportion: `successes` of `trials`, at z standard normal
// deviations (1.96: 95 %). [0, 1] when there are no trials (tests/core/stats_test.cc).
struct Interval {
  double lo = 0, hi = 1;
};
Interval WilsonInterval(int successes, int trials, double z = 1.96);

}  // namespace interceptor
