// The simulator against closed forms: path and speed, pendulum period, velocity response,
// the magnetic link, grabs, pops, collisions and determinism.
#include "sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <mujoco/mujoco.h>

#include "sim/mjcf.h"
#include "core/scenario.h"
#include "core/units.h"

namespace interceptor::sim {
namespace {

Scenario Default() { return LoadDefaultScenario(); }

bool HasEvent(const std::vector<SimEvent>& events, const std::string& kind, const std::string& uav = "") {
  for (const auto& e : events)
    if (e.kind == kind && (uav.empty() || e.uav == uav)) return true;
  return false;
}

TEST(World, TargetFollowsItsCurveAtTheScheduledSpeed) {
  Scenario s = Default();
  s.target.path.shape = PathShape::kRacetrack;
  s.target.path.length = 60;
  s.target.path.width = 20;
  s.target.path.orientation = {DegToRad(20), DegToRad(10), 0};
  s.target.speed_schedule = {{10, 3}, {900, 7}};
  World w(s);
  const FigureEightPath path(s.target.path);
  const Pose X_AW = s.arena.X_WA().inverse();
  double max_dev = 0;
  Vec3 prev = w.Truth().target.p_W;
  double prev_t = w.time();
  std::vector<double> speeds_slow, speeds_fast;
  for (int i = 0; i < 1000; ++i) {
    w.Advance(0.02);
    const Vec3 p = w.Truth().target.p_W;
    max_dev = std::max(max_dev, path.DistanceTo(X_AW.apply(p)));
    const double v = (p - prev).norm() / (w.time() - prev_t);
    if (w.time() > 1.6 && w.time() < 9.9) speeds_slow.push_back(v);
    if (w.time() > 12.1) speeds_fast.push_back(v);
    prev = p;
    prev_t = w.time();
  }
  EXPECT_LT(max_dev, 0.1);
  auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  EXPECT_NEAR(mean(speeds_slow), 3.0, 0.02 * 3.0);
  EXPECT_NEAR(mean(speeds_fast), 7.0, 0.02 * 7.0);
}

// From the hover to 3 m/s, then the schedule's step from 3 to 7 m/s, at 2 m/s^2 (1 m/s half a
// second in, 5 m/s one second into the step), the ball on its tether throughout: taken at once,
// the step pulled it off (seed 30033), and so did a start at 7 m/s.
TEST(World, TheTargetChangesSpeedAtItsAcceleration) {
  Scenario s = Default();
  s.wind.mean = Vec3::Zero();
  s.wind.gust = 0;
  s.target.speed_schedule = {{10, 3}, {900, 7}};
  World w(s);
  bool attached = true;
  int at_05 = 0, at_11 = 0;
  while (w.time() < 14) {
    w.Advance(0.02);
    attached = attached && w.Truth().ball_attached;
    const double v = w.Truth().target.v_W.norm(), t = w.time();
    if (std::abs(t - 0.5) < 0.005) {
      EXPECT_NEAR(v, 1.0, 0.01);
      ++at_05;
    } else if (t > 1.52 && t < 10 - 1e-9) {
      EXPECT_NEAR(v, 3.0, 1e-9) << t;
    } else if (std::abs(t - 11) < 0.005) {
      EXPECT_NEAR(v, 5.0, 0.01);
      ++at_11;
    } else if (t > 12.02) {
      EXPECT_NEAR(v, 7.0, 1e-9) << t;
    }
  }
  EXPECT_TRUE(attached);
  EXPECT_EQ(at_05, 1);
  EXPECT_EQ(at_11, 1);
  // A schedule at 7 m/s from the start.
  s.target.speed_schedule = {{900, 7}};
  World fast(s);
  while (fast.time() < 5) {
    fast.Advance(0.02);
    attached = attached && fast.Truth().ball_attached;
  }
  EXPECT_TRUE(attached);
  EXPECT_NEAR(fast.Truth().target.v_W.norm(), 7.0, 1e-9);
}

TEST(World, BallSwingsWithItsTethersPendulumPeriod) {
  Scenario s = Default();
  s.target.speed_schedule = {{900, 0.3}};
  World w(s);
  w.Advance(4.0);
  const Vec3 travel = w.Truth().target.v_W;
  w.SetTargetFrozen(true);  // a sudden stop starts a small swing
  const BallConfig& b = s.target.ball;
  // Physical pendulum: a 5 g rod of length L and the ball welded below it.
  const double L = b.tether, r = b.diameter / 2, mt = 0.005, mb = b.mass;
  const double I = mt * L * L / 3 + mb * ((L + r) * (L + r) + 0.4 * r * r);
  const double md = mt * L / 2 + mb * (L + r);
  const double expected = 2 * std::numbers::pi * std::sqrt(I / (md * kGravity));
  // Zero crossings of the ball's horizontal offset from the hook along the direction of travel.
  const Vec3 dir = travel.normalized();
  std::vector<double> crossings;
  double prev = 0;
  for (int i = 0; i < 5000; ++i) {
    w.Advance(w.physics_dt());
    const double x = (w.Truth().ball.p_W - w.Truth().target.p_W).dot(dir);
    if (i > 0 && ((prev < 0) != (x < 0))) crossings.push_back(w.time());
    prev = x;
  }
  ASSERT_GE(crossings.size(), 6u);
  const double period = 2 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(period, expected, 0.05 * expected) << "expected " << expected;
}

TEST(World, VelocityStepRisesInTheConfiguredTimeAndRespectsTheCap) {
  Scenario s = Default();
  World w(s);
  w.PlaceUav("uav1", Vec3(0, 0, 6), 0, false);
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  const double v_step = 5.0;
  double t90 = -1, vmax = 0;
  const double t0 = w.time();
  for (int i = 0; i < 300; ++i) {
    c.stamp = w.time();
    c.v_W = Vec3(i < 200 ? v_step : 20.0, 0, 0);  // then ask for far more than the cap
    w.SetCommand("uav1", c);
    w.Advance(0.02);
    const VehicleState st = w.State("uav1");
    if (t90 < 0 && st.v_W.x() >= 0.9 * v_step) t90 = w.time() - t0;
    vmax = std::max(vmax, st.v_W.head<2>().norm());
  }
  EXPECT_GT(t90, 0.5 * s.vehicle.velocity_rise);
  EXPECT_LT(t90, 1.25 * s.vehicle.velocity_rise);
  EXPECT_LE(vmax, s.vehicle.max_speed * 1.01);
  EXPECT_GT(vmax, s.vehicle.max_speed * 0.95);
}

TEST(World, StaleCommandsMakeTheVehicleHold) {
  World w(Default());
  w.PlaceUav("uav1", Vec3(0, 0, 6), 0, false);
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  c.v_W = Vec3(3, 0, 0);
  c.stamp = w.time();
  w.SetCommand("uav1", c);  // sent once, never refreshed
  w.Advance(6.0);
  EXPECT_LT(w.State("uav1").v_W.norm(), 0.3);
}

TEST(World, MagneticLinkHoldsBelowAndReleasesAboveTheThreshold) {
  Scenario s = Default();
  s.target.speed_schedule = {{900, 0.1}};
  for (double fraction : {0.8, 1.5}) {
    World w(s);
    w.SetTargetFrozen(true);
    w.Advance(1.0);
    // Ramp a horizontal pull slowly (quasi-static), so the link tension is the pull itself.
    const double peak = fraction * s.target.ball.release_force;
    for (int i = 0; i < 1500; ++i) {  // a 12 s ramp: five swing periods
      w.SetBallExternalForce(Vec3(peak * std::min(1.0, i / 1200.0), 0, 0));
      w.Advance(0.01);
    }
    const auto ev = w.TakeEvents();
    if (fraction < 1) {
      EXPECT_TRUE(w.Truth().ball_attached);
      EXPECT_FALSE(HasEvent(ev, "ball_released"));
    } else {
      EXPECT_FALSE(w.Truth().ball_attached);
      EXPECT_TRUE(HasEvent(ev, "ball_released"));
    }
  }
}

// The compiled model's bytes, the magnet's activation (which MuJoCo 2.2 keeps only in mjModel)
// left out: what the world may change while it runs is in mjData or in the world.
std::vector<unsigned char> ModelBytes(World& w) {
  const mjModel* m = w.model().m();
  std::vector<unsigned char> bytes(static_cast<const unsigned char*>(m->buffer),
                                   static_cast<const unsigned char*>(m->buffer) + m->nbuffer);
  const auto eq = reinterpret_cast<const unsigned char*>(m->eq_active) - static_cast<const unsigned char*>(m->buffer);
  std::fill_n(bytes.begin() + eq, m->neq, 0);
  return bytes;
}

TEST(World, BasketPassThroughTheBallGrabsItAndTripsTheSwitch) {
  Scenario s = Default();
  s.target.speed_schedule = {{900, 0.1}};
  World w(s);
  const std::vector<unsigned char> model_before = ModelBytes(w);
  w.SetTargetFrozen(true);
  w.Advance(2.0);
  const Vec3 ball = w.Truth().ball.p_W;
  // Come in along +x at the ball's height; the basket centre is 0.6 m ahead and 0.04 m below the CoM.
  w.PlaceUav("uav1", ball + Vec3(-3.0, 0, 0.04), 0, true);
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  c.extend_arm = true;
  bool grabbed = false;
  std::vector<SimEvent> all;
  for (int i = 0; i < 250 && !grabbed; ++i) {
    c.stamp = w.time();
    const double dx = (ball - w.State("uav1").p_W).x();
    c.v_W = Vec3(dx > 0.0 ? 1.5 : 0.0, 0, 0.5 * (ball.z() + 0.04 - w.State("uav1").p_W.z()));
    w.SetCommand("uav1", c);
    w.Advance(0.02);
    for (auto& e : w.TakeEvents()) all.push_back(e);
    grabbed = HasEvent(all, "ball_in_basket", "uav1");
  }
  EXPECT_TRUE(HasEvent(all, "ball_released"));
  EXPECT_TRUE(grabbed);
  EXPECT_TRUE(w.LimitSwitch("uav1"));
  EXPECT_TRUE(w.State("uav1").limit_switch);
  // The gate closed behind the ball: it is there now, and the model is as it was built.
  EXPECT_FALSE(w.GeomGone(mj_name2id(w.model().m(), mjOBJ_GEOM, names::BasketGate("uav1").c_str())));
  EXPECT_EQ(ModelBytes(w), model_before);
}

TEST(World, NeedlesPopABalloon) {
  Scenario s = Default();
  World w(s);
  EXPECT_TRUE(w.GeomGone(mj_name2id(w.model().m(), mjOBJ_GEOM, names::BasketGate("uav1").c_str())));  // open
  const std::vector<unsigned char> model_before = ModelBytes(w);
  w.Advance(0.5);
  const Vec3 balloon = w.Truth().balloons_W[0];
  const double yaw = 0.3;
  const Vec3 dir(std::cos(yaw), std::sin(yaw), 0);
  // A line of sight through the balloon to a point behind it: blocked while it is there.
  const Vec3 eye = balloon + Vec3(0, -6, 0), behind = balloon + Vec3(0, 3, 0);
  EXPECT_FALSE(w.LineOfSightClear(eye, behind, "", names::kTarget));
  w.PlaceUav("uav3", balloon - 4.0 * dir + Vec3(0, 0, 0.04), yaw, true);
  VehicleCommand c;
  c.mode = FlightMode::kVelocity;
  c.extend_arm = true;
  bool popped = false;
  for (int i = 0; i < 300 && !popped; ++i) {
    c.stamp = w.time();
    c.v_W = 2.0 * dir;
    w.SetCommand("uav3", c);
    w.Advance(0.02);
    popped = HasEvent(w.TakeEvents(), "balloon_burst", "uav3");
  }
  EXPECT_TRUE(popped);
  EXPECT_TRUE(w.Truth().balloon_popped[0]);
  EXPECT_TRUE(w.GeomGone(mj_name2id(w.model().m(), mjOBJ_GEOM, names::BalloonGeom(0).c_str())));
  // Gone: the line of sight is clear, and the model is as it was built.
  const Vec3 now = w.Truth().balloons_W[0];
  EXPECT_TRUE(w.LineOfSightClear(now + Vec3(0, -6, 0), now + Vec3(0, 3, 0), "", names::kTarget));
  EXPECT_EQ(ModelBytes(w), model_before);
}

TEST(World, TwoVehiclesFlownIntoEachOtherCollide) {
  World w(Default());
  w.PlaceUav("uav1", Vec3(-3, 10, 6), 0, false);
  w.PlaceUav("uav2", Vec3(3, 10, 6), std::numbers::pi, false);
  VehicleCommand a, b;
  a.mode = b.mode = FlightMode::kVelocity;
  bool collided = false;
  for (int i = 0; i < 200 && !collided; ++i) {
    a.stamp = b.stamp = w.time();
    a.v_W = Vec3(2, 0, 0);
    b.v_W = Vec3(-2, 0, 0);
    w.SetCommand("uav1", a);
    w.SetCommand("uav2", b);
    w.Advance(0.02);
    collided = HasEvent(w.TakeEvents(), "uav_collision");
  }
  EXPECT_TRUE(collided);
}

TEST(World, TakeoffAndLandingInTheZone) {
  World w(Default());
  VehicleCommand c;
  c.mode = FlightMode::kTakeoff;
  c.takeoff_altitude = 4;
  std::vector<SimEvent> all;
  for (int i = 0; i < 400; ++i) {
    if (i == 250) c.mode = FlightMode::kLand;
    c.stamp = w.time();
    w.SetCommand("uav2", c);
    w.Advance(0.05);
    for (auto& e : w.TakeEvents()) all.push_back(e);
  }
  EXPECT_TRUE(HasEvent(all, "takeoff", "uav2"));
  bool landed_in_zone = false;
  for (const auto& e : all) landed_in_zone |= e.kind == "landing" && e.uav == "uav2" && e.in_zone;
  EXPECT_TRUE(landed_in_zone);
  EXPECT_FALSE(HasEvent(all, "crash"));
}

TEST(World, ScenarioFaultsKillAVehicleAndBlackOutACamera) {
  Scenario s = Default();
  FaultConfig dead;
  dead.at = 3;
  dead.uav = "uav2";
  dead.kind = FaultKind::kDead;
  FaultConfig dark;
  dark.at = 1;
  dark.until = 2;
  dark.uav = "uav1";
  dark.kind = FaultKind::kCameraBlackout;
  s.faults = {dead, dark};
  World w(s);
  VehicleCommand c;
  c.mode = FlightMode::kTakeoff;
  c.takeoff_altitude = 5;
  std::vector<SimEvent> all;
  bool dark_seen = false, dark_after = true;
  for (int i = 0; i < 1000; ++i) {
    c.stamp = w.time();
    w.SetCommand("uav1", c);
    w.SetCommand("uav2", c);
    w.Advance(0.02);
    if (w.time() > 1.1 && w.time() < 1.9) dark_seen |= w.CameraBlackout("uav1");
    if (w.time() > 2.1) dark_after &= !w.CameraBlackout("uav1");
    for (auto& e : w.TakeEvents()) all.push_back(e);
  }
  EXPECT_TRUE(dark_seen);
  EXPECT_TRUE(dark_after);
  EXPECT_TRUE(w.State("uav2").dead);
  // A dead vehicle's autopilot lands it where it is and it stays down, whatever it is told.
  EXPECT_FALSE(w.State("uav2").armed);
  EXPECT_LT(w.State("uav2").p_W.z(), 0.5);
  EXPECT_GT(w.State("uav1").p_W.z(), 4.0);
  bool landed = false;
  for (const auto& e : all) landed |= e.kind == "landing" && e.uav == "uav2";
  EXPECT_TRUE(landed);
}

TEST(World, IdenticalSeedsGiveIdenticalGroundTruth) {
  Scenario s = Default();
  s.wind.gust = 2;
  World a(s), b(s);
  VehicleCommand c;
  c.mode = FlightMode::kTakeoff;
  for (int i = 0; i < 200; ++i) {
    c.stamp = a.time();
    a.SetCommand("uav1", c);
    b.SetCommand("uav1", c);
    a.Advance(0.02);
    b.Advance(0.02);
  }
  EXPECT_EQ(a.Truth().ball.p_W, b.Truth().ball.p_W);
  EXPECT_EQ(a.Truth().uavs.at("uav1").p_W, b.Truth().uavs.at("uav1").p_W);
  EXPECT_EQ(a.Truth().balloons_W, b.Truth().balloons_W);
}

}  // namespace
}  // namespace interceptor::sim

namespace interceptor::sim {
namespace {

// The contacts of the current state with nets, as MuJoCo's own bitmask filter finds them.
std::vector<std::pair<int, int>> NetContactsWithoutTheWorldsFilter(World& w) {
  mjModel* m = w.model().m();
  mjData* d = w.model().d();
  const auto saved = mjcb_contactfilter;
  mjcb_contactfilter = nullptr;
  mj_forward(m, d);
  mjcb_contactfilter = saved;
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < d->ncon; ++i) {
    const std::string n1 =
        mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom1) ? mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom1) : "";
    const std::string n2 =
        mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom2) ? mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom2) : "";
    if (n1.rfind("net/", 0) == 0 || n2.rfind("net/", 0) == 0)
      pairs.emplace_back(d->contact[i].geom1, d->contact[i].geom2);
  }
  return pairs;
}

TEST(World, TheNetsReachCullsNoContactMujocoFinds) {
  const Scenario s = Default();
  World w(s);
  const Pose X_WA = s.arena.X_WA();
  const double hy = s.arena.size.y() / 2, h = s.arena.size.z();
  int found = 0;
  // A vehicle flown into the north wall and up into the ceiling, a centimetre at a time, tilted.
  for (double gap = -0.8; gap <= 0.2; gap += 0.01) {
    for (const Vec3& p_A : {Vec3(5, hy + gap, 8), Vec3(-5, 3, h + gap)}) {
      w.PlaceUav("uav1", X_WA.apply(p_A), 0.3, true);
      for (const auto& [g1, g2] : NetContactsWithoutTheWorldsFilter(w)) {
        ++found;
        EXPECT_FALSE(w.NetOutOfReach(g1, g2)) << "gap " << gap;
      }
    }
  }
  EXPECT_GT(found, 20);
  // Far from every net, every pair with a net is out of reach.
  w.PlaceUav("uav1", X_WA.apply(Vec3(0, 0, 8)), 0, true);
  const mjModel* m = w.model().m();
  const int net = mj_name2id(m, mjOBJ_GEOM, "net/north"), rotor = mj_name2id(m, mjOBJ_GEOM, "uav/uav1/rotor0");
  EXPECT_TRUE(w.NetOutOfReach(net, rotor));
  EXPECT_TRUE(w.NetOutOfReach(rotor, net));
}

// The model's excluded body pairs are ones MuJoCo's own filter refuses geom pair by geom pair (one
// weld, or parent and child), so excluding them changes no contact; and the zone's lines, which
// never collide, are in a body the broad phase leaves out.
TEST(World, ExcludedBodyPairsAreOnesTheFilterRefuses) {
  World w(Default());
  const mjModel* m = w.model().m();
  ASSERT_GE(m->nexclude, 3 + 3);  // the static bodies among themselves, each vehicle and its arm
  const auto refused = [m](int g1, int g2) {
    const int w1 = m->body_weldid[m->geom_bodyid[g1]], w2 = m->body_weldid[m->geom_bodyid[g2]];
    const int p1 = m->body_weldid[m->body_parentid[w1]], p2 = m->body_weldid[m->body_parentid[w2]];
    const bool bits =
        (m->geom_contype[g1] & m->geom_conaffinity[g2]) || (m->geom_contype[g2] & m->geom_conaffinity[g1]);
    return !bits || w1 == w2 || (w1 && w2 && (w1 == p2 || w2 == p1));
  };
  for (int e = 0; e < m->nexclude; ++e) {
    const int b1 = (m->exclude_signature[e] >> 16) - 1, b2 = (m->exclude_signature[e] & 0xFFFF) - 1;
    for (int g1 = m->body_geomadr[b1]; g1 < m->body_geomadr[b1] + m->body_geomnum[b1]; ++g1)
      for (int g2 = m->body_geomadr[b2]; g2 < m->body_geomadr[b2] + m->body_geomnum[b2]; ++g2)
        EXPECT_TRUE(refused(g1, g2)) << mj_id2name(m, mjOBJ_BODY, b1) << " / " << mj_id2name(m, mjOBJ_BODY, b2);
  }
  const int zone = mj_name2id(m, mjOBJ_BODY, names::kZone);
  ASSERT_GE(zone, 0);
  for (int g = m->body_geomadr[zone]; g < m->body_geomadr[zone] + m->body_geomnum[zone]; ++g)
    EXPECT_EQ(m->geom_contype[g] | m->geom_conaffinity[g], 0);
}

}  // namespace
}  // namespace interceptor::sim
