// Order statistics for reports and campaigns.
#pragma once

#include <vector>

namespace interceptor {

// The q-quantile (0..1) of the values by linear interpolation between order statistics; NaN when
// there are none. Takes its argument by value: it sorts a copy.
double Percentile(std::vector<double> values, double q);

}  // namespace interceptor
