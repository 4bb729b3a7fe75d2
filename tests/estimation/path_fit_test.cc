// (d) Path fit: RMS error <= 0.5 m after 60 s of measurements with 0.3 m noise, for both shapes
// and a tilted plane.
#include "estimation/path_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/units.h"

namespace interceptor {
namespace {

struct FitCase {
  const char* name;
  FigureEightParams truth;
  double speed;
};

class PathFitTest : public ::testing::TestWithParam<FitCase> {};

TEST_P(PathFitTest, RecoversTheEightWithinHalfAMetre) {
  const FitCase& c = GetParam();
  const FigureEightPath truth(c.truth);
  std::mt19937_64 gen(11);
  std::normal_distribution<double> noise(0, 0.3);
  std::vector<Vec3> pts;
  for (double t = 0; t < 60; t += 0.1)
    pts.push_back(truth.Position(c.speed * t) + Vec3(noise(gen), noise(gen), noise(gen)));
  const PathFit fit = FitFigureEight(pts);
  ASSERT_TRUE(fit.summary.usable()) << fit.summary.message;
  EXPECT_LT(fit.summary.final_cost, fit.summary.initial_cost);
  EXPECT_EQ(fit.params.shape, c.truth.shape);
  // RMS distance of the true curve to the fitted one.
  const FigureEightPath fitted(fit.params);
  double sum = 0;
  int n = 0;
  for (const Vec3& p : truth.points()) {
    if (n++ % 8) continue;
    const double d = fitted.DistanceTo(p);
    sum += d * d;
  }
  const double rms = std::sqrt(sum / (n / 8.0));
  std::printf("%s: fit RMS error %.3f m (residual %.3f m, coverage %.2f, %d iterations)\n", c.name, rms, fit.rms,
              fit.coverage, fit.summary.iterations);
  EXPECT_LE(rms, 0.5);
  EXPECT_TRUE(fit.good);
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, PathFitTest,
    ::testing::Values(
        FitCase{"lemniscate", {PathShape::kLemniscate, Vec3(3, -2, 10), 50, 20, {0.3, 0, 0}}, 3.0},
        FitCase{"racetrack", {PathShape::kRacetrack, Vec3(-4, 5, 11), 60, 20, {-0.5, 0, 0}}, 3.0},
        FitCase{"tilted lemniscate",
                {PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {DegToRad(25), DegToRad(12), DegToRad(-8)}},
                7.0},
        FitCase{"tilted racetrack",
                {PathShape::kRacetrack, Vec3(0, 0, 10), 56, 18, {DegToRad(-40), DegToRad(-10), DegToRad(15)}},
                7.0}),
    [](const ::testing::TestParamInfo<FitCase>& param_info) {
      std::string n = param_info.param.name;
      for (char& ch : n)
        if (ch == ' ') ch = '_';
      return n;
    });

TEST(PathFit, TooFewPointsSaysSo) {
  const PathFit fit = FitFigureEight({Vec3(0, 0, 0), Vec3(1, 0, 0)});
  EXPECT_EQ(fit.summary.termination, SolverTermination::kTooFewPoints);
  EXPECT_FALSE(fit.good);
}

TEST(PathFit, PlaneNormalOfATiltedSet) {
  std::vector<Vec3> pts;
  const Mat3 R = RotationFromEulerZYX({0.2, 0.3, 0.1});
  for (int i = 0; i < 100; ++i) pts.push_back(R * Vec3(i % 10, i / 10, 0));
  const PlaneFit p = FitPlane(pts);
  EXPECT_NEAR(std::abs(p.normal.dot(R.col(2))), 1, 1e-9);
  EXPECT_NEAR(p.rms, 0, 1e-6);
}

}  // namespace
}  // namespace interceptor

namespace interceptor {
namespace {

// The fit says why it did not fit: points on a line span no plane; options that cannot work are
// refused before anything is fitted.
TEST(PathFit, DegenerateInputAndInvalidOptionsSaySo) {
  std::vector<Vec3> line;
  for (int i = 0; i < 100; ++i) line.emplace_back(0.5 * i, 0, 10);
  const PathFit flat = FitFigureEight(line);
  EXPECT_EQ(flat.summary.termination, SolverTermination::kBadInput);
  EXPECT_FALSE(flat.summary.usable());
  EXPECT_FALSE(flat.good);
  PathFitParams bad;
  bad.min_points = 3;
  EXPECT_FALSE(bad.Validate().empty());
  const PathFit refused = FitFigureEightShape(line, PathShape::kLemniscate, bad);
  EXPECT_EQ(refused.summary.termination, SolverTermination::kInvalidOptions);
  EXPECT_EQ(refused.summary.message, bad.Validate());
}

}  // namespace
}  // namespace interceptor

namespace interceptor {
namespace {

// Six seconds of the ball on a straight leg fit an eight folded along them (both legs on the
// data, so it is close and covered) as well as any: such a fit is not good, whatever its
// residual and coverage. Seed 70016 planned its grabs on a racetrack 1.7 m wide fitted to the
// first 19 m of a 19 m wide one, and met the ball from behind.
TEST(PathFit, AnEightFoldedAlongAStraightStretchIsNotGood) {
  const FigureEightPath truth({PathShape::kRacetrack, Vec3(5.4, 0.4, 8.7), 51.7, 18.65, {DegToRad(12.3), 0, 0}});
  constexpr double kSpeed = 3.2, kSeconds = 6.0;
  double start = 0, flattest = 1e9;
  for (double s = 0; s < truth.length(); s += 1.0) {
    double turn = 0;
    for (double a = s; a < s + kSpeed * kSeconds; a += 1.0)
      turn += std::acos(
          std::clamp(truth.Tangent(std::fmod(a, truth.length())).dot(truth.Tangent(std::fmod(a + 1.0, truth.length()))),
                     -1.0, 1.0));
    if (turn < flattest) flattest = turn, start = s;
  }
  std::mt19937_64 gen(70016);
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<Vec3> pts;
  for (double t = 0; t < kSeconds; t += 0.1)
    pts.push_back(truth.Position(std::fmod(start + kSpeed * t, truth.length())) +
                  Vec3(noise(gen), noise(gen), noise(gen)));
  const PathFit fit = FitFigureEight(pts);
  ASSERT_TRUE(fit.summary.usable()) << fit.summary.message;
  std::printf("fit to a straight stretch: %s %.1f x %.1f m, residual %.2f m, coverage %.2f\n",
              ToString(fit.params.shape), fit.params.length, fit.params.width, fit.rms, fit.coverage);
  // Close and covered: the width alone tells the fold.
  EXPECT_LT(fit.rms, PathFitParams{}.good_rms);
  EXPECT_GT(fit.coverage, PathFitParams{}.good_coverage);
  EXPECT_LT(fit.params.width, PathFitParams{}.good_min_width);
  EXPECT_FALSE(fit.good);
}

}  // namespace
}  // namespace interceptor
