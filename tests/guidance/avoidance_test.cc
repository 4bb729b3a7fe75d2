#include "guidance/avoidance.h"

#include <gtest/gtest.h>

#include <random>

#include "safety_model.h"

namespace interceptor {
namespace {

TEST(Avoidance, HeadOnConflictSlowsTheLowerPriorityVehicle) {
  CollisionAvoidance ca;
  // GIVEN another vehicle 10 m dead ahead, coming at 4 m/s, with higher priority
  const std::vector<Neighbour> others{{"b", Vec3(10, 0, 0), Vec3(-4, 0, 0), 1}};
  const AvoidanceResult r = ca.Filter(Vec3::Zero(), Vec3(4, 0, 0), 0, Vec3(4, 0, 0), others);
  EXPECT_EQ(r.conflicts, 1);
  EXPECT_LT(r.v_W.x(), 4);
  // The higher-priority vehicle does not yield.
  const std::vector<Neighbour> low{{"a", Vec3(0, 0, 0), Vec3(4, 0, 0), 0}};
  EXPECT_EQ(ca.Filter(Vec3(10, 0, 0), Vec3(-4, 0, 0), 1, Vec3(-4, 0, 0), low).v_W, Vec3(-4, 0, 0));
}

TEST(Avoidance, OffAxisOutsideTheConeAndBehindAreIgnored) {
  CollisionAvoidance ca;
  // Passing 10 m to the side: outside the 3 m cone.
  const std::vector<Neighbour> side{{"b", Vec3(20, 10, 0), Vec3(-4, 0, 0), 1}};
  EXPECT_EQ(ca.Filter(Vec3::Zero(), Vec3(4, 0, 0), 0, Vec3(4, 0, 0), side).conflicts, 0);
  // Behind and opening.
  const std::vector<Neighbour> behind{{"b", Vec3(-10, 0, 0), Vec3(-4, 0, 0), 1}};
  EXPECT_EQ(ca.Filter(Vec3::Zero(), Vec3(4, 0, 0), 0, Vec3(4, 0, 0), behind).conflicts, 0);
}

// (f) Zero collisions in 10,000 random pairwise encounters at up to the speed cap.
TEST(Avoidance, NoCollisionInTenThousandRandomEncounters) {
  CollisionAvoidance ca;
  std::mt19937_64 gen(2021);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  // The plain build flies all 10,000; the sanitizer build (ten times slower) the first 2,000 of
  // the same sequence, its job there being memory and undefined behaviour, not the rate.
#ifdef __SANITIZE_ADDRESS__
  constexpr int kEncounters = 2000;
#else
  constexpr int kEncounters = 10000;
#endif
  constexpr double kDt = 0.02, kLength = 20.0;
  constexpr double kCollision = 1.2;  // [m] two 1.2 m vehicles touch when their centres are this close
  int collisions = 0;
  double min_sep = 1e9;
  for (int e = 0; e < kEncounters; ++e) {
    testing::PointVehicle a, b;
    // Both head for a common crossing point (with a small random miss) from 15-40 m away.
    const Vec3 meet(u(gen) * 5, u(gen) * 5, 10 + u(gen) * 3);
    const double az_a = u(gen) * 3.14159265, az_b = u(gen) * 3.14159265;
    a.p = meet + (15 + 25 * unit(gen)) * Vec3(std::cos(az_a), std::sin(az_a), 0.1 * u(gen));
    b.p = meet + (15 + 25 * unit(gen)) * Vec3(std::cos(az_b), std::sin(az_b), 0.1 * u(gen));
    if ((a.p - b.p).norm() < 10) {  // spawned on top of each other: not an encounter
      --e;
      continue;
    }
    const double va = a.v_cap * (0.3 + 0.7 * unit(gen)), vb = b.v_cap * (0.3 + 0.7 * unit(gen));
    const Vec3 goal_a = meet + (meet - a.p), goal_b = meet + (meet - b.p);
    const int pa = static_cast<int>(unit(gen) * 3), pb = static_cast<int>(unit(gen) * 3);
    a.v = va * (goal_a - a.p).normalized();
    b.v = vb * (goal_b - b.p).normalized();
    double ep_min = 1e9;
    for (double t = 0; t < kLength; t += kDt) {
      const Vec3 ca_cmd = va * (goal_a - a.p).normalized(), cb_cmd = vb * (goal_b - b.p).normalized();
      const Vec3 fa = ca.Filter(a.p, a.v, pa, ca_cmd, {{"b", b.p, b.v, pb}}).v_W;
      const Vec3 fb = ca.Filter(b.p, b.v, pb, cb_cmd, {{"a", a.p, a.v, pa}}).v_W;
      a.Step(fa, kDt);
      b.Step(fb, kDt);
      ep_min = std::min(ep_min, (a.p - b.p).norm());
    }
    collisions += ep_min < kCollision;
    min_sep = std::min(min_sep, ep_min);
  }
  RecordProperty("min_separation_m", std::to_string(min_sep));
  std::printf("avoidance: %d collisions in %d encounters, minimum separation %.3f m\n", collisions, kEncounters,
              min_sep);
  EXPECT_EQ(collisions, 0);
}

}  // namespace
}  // namespace interceptor
