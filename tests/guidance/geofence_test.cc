#include "guidance/geofence.h"

#include <gtest/gtest.h>

#include <random>

#include "core/units.h"
#include "safety_model.h"

namespace interceptor {
namespace {

const Vec3 kArena(100, 60, 20);
const Pose kX_WA{RotZ(DegToRad(72)), Vec3::Zero()};  // yawed 18 deg from north

TEST(Geofence, QuickhullOfTheArenaHasSixFaces) {
  const Geofence g = Geofence::ForArena(kArena, kX_WA);
  ASSERT_TRUE(g.ok()) << g.reason();
  EXPECT_EQ(g.faces().size(), 6u);
  EXPECT_NEAR(g.Clearance(Vec3(0, 0, 10)), 10, 1e-9);  // floor and ceiling 10 m away
  EXPECT_TRUE(g.Contains(kX_WA.apply(Vec3(49, 29, 1))));
  EXPECT_FALSE(g.Contains(kX_WA.apply(Vec3(51, 0, 5))));
}

TEST(Geofence, NearestPointOnAFaceIsItsProjection) {
  const Geofence g = Geofence::ForArena(kArena, Pose{});
  const Vec3 p(45, 3, 4);
  double best = 1e9;
  Vec3 nearest = Vec3::Zero();
  for (const HullFace& f : g.faces()) {
    const Vec3 q = g.NearestPoint(f, p);
    if ((q - p).norm() < best) best = (q - p).norm(), nearest = q;
  }
  EXPECT_NEAR(best, 4, 1e-9);  // 4 m off the floor is nearer than 5 m off the east wall
  EXPECT_NEAR((nearest - Vec3(45, 3, 0)).norm(), 0, 1e-9);
}

TEST(Geofence, RepelsInsideTheMarginAndLeavesTheMiddleAlone) {
  const Geofence g = Geofence::ForArena(kArena, Pose{});
  EXPECT_EQ(g.Filter(Vec3(0, 0, 10), Vec3(1, 2, 0)), Vec3(1, 2, 0));
  const Vec3 v = g.Filter(Vec3(48, 0, 10), Vec3::Zero());  // 2 m from the east wall, at rest
  EXPECT_LT(v.x(), 0);
  // Flying straight at the wall from close by is cut to (almost) nothing outward.
  EXPECT_LT(g.Filter(Vec3(48.9, 0, 10), Vec3(8, 0, 0)).x(), 0.5);
}

TEST(Geofence, RejectsDegenerateInput) {
  EXPECT_FALSE(Geofence({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}).ok());
  EXPECT_FALSE(Geofence({Vec3(0, 0, 0)}).ok());
}

// (e) Zero breaches in 10,000 episodes of random commanded velocities up to the speed cap.
TEST(Geofence, NoBreachInTenThousandRandomEpisodes) {
  const Geofence g = Geofence::ForArena(kArena, kX_WA);
  std::mt19937_64 gen(2020);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  constexpr int kEpisodes = 10000;
  constexpr double kDt = 0.02, kLength = 20.0;
  int breaches = 0;
  double min_clearance = 1e9;
  for (int e = 0; e < kEpisodes; ++e) {
    testing::PointVehicle veh;
    veh.p = kX_WA.apply(Vec3(u(gen) * 45, u(gen) * 25, 2 + 16 * unit(gen)));
    Vec3 cmd = Vec3::Zero();
    bool breached = false;
    for (double t = 0; t < kLength; t += kDt) {
      if (unit(gen) < kDt / 1.5) {  // a new random command about every 1.5 s, up to the cap
        const double speed = veh.v_cap * unit(gen), az = u(gen) * 3.14159265;
        cmd = Vec3(speed * std::cos(az), speed * std::sin(az), 3 * u(gen));
      }
      veh.Step(g.Filter(veh.p, cmd), kDt);
      const double c = g.Clearance(veh.p);
      min_clearance = std::min(min_clearance, c);
      breached |= c < 0;
    }
    breaches += breached;
  }
  RecordProperty("min_clearance_m", std::to_string(min_clearance));
  std::printf("geofence: %d breaches in %d episodes, minimum clearance %.3f m\n", breaches, kEpisodes, min_clearance);
  EXPECT_EQ(breaches, 0);
}

}  // namespace
}  // namespace interceptor
