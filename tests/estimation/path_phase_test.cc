#include "estimation/path_phase.h"

#include <gtest/gtest.h>

#include <random>

namespace interceptor {
namespace {

double ArcError(double a, double b, double lap) {
  double d = std::fmod(std::abs(a - b), lap);
  return std::min(d, lap - d);
}

// A target flying the lemniscate at 7 m/s, seen in short passes (0.3 s at 25 Hz, 0.5 m of noise)
// every few seconds, as a grabber waiting at a stand-off point sees it.
TEST(PathPhase, TracksTheArcThroughTheGapsAndTheCrossing) {
  const FigureEightPath path({PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {}});
  const double lap = path.length(), speed = 7.0;
  std::mt19937_64 gen(3);
  std::normal_distribution<double> noise(0, 0.5);
  PathPhaseTracker tr;
  double worst_late = 0;
  for (double t = 0; t < 120; t += 0.04) {
    const bool seen = std::fmod(t, 6.0) < 0.3;
    const double s_true = std::fmod(15 + speed * t, lap);
    if (seen) {
      const Vec3 p = path.Position(s_true) + Vec3(noise(gen), noise(gen), noise(gen));
      // The hint a fresh filter gives: no velocity yet.
      tr.Update(path, p, Vec3::Zero(), 6.0, t);
    }
    if (t > 30 && tr.valid(t)) worst_late = std::max(worst_late, ArcError(tr.ArcAt(path, t), s_true, lap));
  }
  EXPECT_NEAR(tr.rate(), speed, 0.1);
  EXPECT_LT(worst_late, 1.5);  // [m] of arc, through gaps of almost 6 s
}

TEST(PathPhase, TheWayRoundComesFromTheVelocityHintThenFromTheFixes) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3(0, 0, 10), 56, 20, {}});
  PathPhaseTracker tr;
  const double s0 = 30;
  // Going against the arc length: the hint says so from the first fix.
  for (int i = 0; i < 5; ++i) {
    const double t = 0.04 * i, s = s0 - 7.0 * t;
    tr.Update(path, path.Position(s), -7.0 * path.Tangent(s), 7.0, t);
  }
  ASSERT_TRUE(tr.valid(0.2));
  EXPECT_LT(tr.rate(), -6.0);
  // A measurement off the path is not the target.
  EXPECT_FALSE(tr.Update(path, path.Position(s0) + Vec3(0, 0, 8), Vec3::Zero(), 7.0, 0.3));
  // One on the path but half a lap from the prediction is an odd fix: the track holds ...
  const double rate = tr.rate();
  EXPECT_FALSE(tr.Update(path, path.Position(s0 + path.length() / 2), Vec3::Zero(), 7.0, 0.32));
  EXPECT_DOUBLE_EQ(tr.rate(), rate);
  EXPECT_TRUE(tr.valid(0.32));
  // ... until several in a row say the track is wrong: it starts again from them.
  for (int i = 0; i < 3; ++i)
    tr.Update(path, path.Position(s0 + path.length() / 2 - 0.3 * i), Vec3::Zero(), 7.0, 0.36 + 0.04 * i);
  EXPECT_NEAR(std::fmod(tr.ArcAt(path, 0.44) - s0 + 2 * path.length(), path.length()), path.length() / 2, 2.0);
}

// The way round from a track in time order: positions measured with 0.3 m of noise every 0.1 s
// (the tracking task's), both ways round; too few to tell, none.
TEST(PathPhase, TheWayRoundComesFromATrackInTimeOrder) {
  const FigureEightPath path({PathShape::kLemniscate, Vec3(0, 0, 10), 50, 20, {}});
  std::mt19937_64 gen(5);
  std::normal_distribution<double> noise(0, 0.3);
  for (const double dir : {1.0, -1.0}) {
    std::vector<Vec3> track;
    for (double t = 0; t < 60; t += 0.1)
      track.push_back(path.Position(40 + dir * 7.0 * t) + Vec3(noise(gen), noise(gen), noise(gen)));
    EXPECT_EQ(PathDirection(path, track), static_cast<int>(dir));
  }
  EXPECT_EQ(PathDirection(path, {path.Position(3)}), 0);
}

// A known way round holds against a glimpse's fixes: a ball seen for a fifth of a second, its
// fixes a metre off each (range errors), and a fresh filter's hint that points the other way.
TEST(PathPhase, AKnownWayRoundHoldsAgainstAGlimpse) {
  const FigureEightPath path({PathShape::kRacetrack, Vec3(0, 0, 10), 56, 20, {}});
  PathPhaseTracker tr;
  tr.set_direction(-1);
  tr.Reset();  // the way round is kept
  ASSERT_EQ(tr.direction(), -1);
  const double s0 = 30;
  const double errors[] = {-1.0, 0.9, 1.1, -0.2, 1.3};
  for (int i = 0; i < 5; ++i) {
    const double t = 0.04 * i, s = s0 - 7.0 * t;
    tr.Update(path, path.Position(s) + errors[i] * path.Tangent(s), 7.0 * path.Tangent(s), 7.0, t);
  }
  ASSERT_TRUE(tr.valid(0.2));
  EXPECT_LT(tr.rate(), -5.0);
}

}  // namespace
}  // namespace interceptor
