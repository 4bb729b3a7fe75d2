#include "perception/mot_metrics.h"

#include <gtest/gtest.h>

namespace interceptor::perception {
namespace {

MotObject T(int id, double x) { return {id, Vec2(x, 0), 5, false}; }
MotObject H(int id, double x) { return {id, Vec2(x, 0), 0, false}; }

TEST(MotMetrics, HandWorkedSequence) {
  // Truth a at x=0 and b at x=100 for 4 frames.
  // Frame 1: both found (h1, h2). Frame 2: a found by h1, b missed, a false positive at 300.
  // Frame 3: a found by h3 (a switch), b by h2. Frame 4: both found (h3, h2).
  MotAccumulator acc;
  acc.Frame({T(1, 0), T(2, 100)}, {H(1, 1), H(2, 101)});
  acc.Frame({T(1, 0), T(2, 100)}, {H(1, 1), H(9, 300)});
  acc.Frame({T(1, 0), T(2, 100)}, {H(3, 1), H(2, 99)});
  acc.Frame({T(1, 0), T(2, 100)}, {H(3, 0), H(2, 100)});
  const MotSummary s = acc.Summary();
  EXPECT_EQ(s.objects, 8);
  EXPECT_EQ(s.misses, 1);
  EXPECT_EQ(s.false_positives, 1);
  EXPECT_EQ(s.switches, 1);
  EXPECT_NEAR(s.mota, 1.0 - 3.0 / 8.0, 1e-12);
  // IDF1: best global pairs a-h1 (2 frames) or a-h3 (2), b-h2 (3): IDTP = 5; predictions 8.
  EXPECT_NEAR(s.idf1, 2.0 * 5 / (8 + 8), 1e-12);
}

TEST(MotMetrics, DontCareObjectsCountNeitherWay) {
  MotAccumulator acc;
  MotObject small = T(1, 0);
  small.dont_care = true;
  acc.Frame({small}, {H(1, 0)});  // matched: no false positive
  acc.Frame({small}, {});         // unmatched: no miss
  const MotSummary s = acc.Summary();
  EXPECT_EQ(s.objects, 0);
  EXPECT_EQ(s.false_positives, 0);
  EXPECT_EQ(s.misses, 0);
}

}  // namespace
}  // namespace interceptor::perception
