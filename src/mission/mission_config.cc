#include "mission/mission_config.h"

#include <cmath>

namespace interceptor {

namespace {
constexpr double kScanInset = 6.0;          // [m] scan lines this far inside the long walls
constexpr double kScanHalfLength = 30.0;    // [m]
constexpr double kLawnmowerAltitude = 3.5;  // [m]
constexpr double kLawnmowerSpacing = 14.0;  // [m] between rows (the gimbal sees far to each side)
constexpr double kLawnmowerInset = 6.0;     // [m]
}  // namespace

const char* ToString(GrabStrategy s) { return s == GrabStrategy::kPursuit ? "pursuit" : "standoff"; }
bool ParseGrabStrategy(const std::string& t, GrabStrategy& s) {
  if (t == "pursuit")
    s = GrabStrategy::kPursuit;
  else if (t == "standoff")
    s = GrabStrategy::kStandoff;
  else
    return false;
  return true;
}

MissionConfig MakeMissionConfig(const Scenario& s, const UavConfig& u, int index, GrabStrategy strategy) {
  MissionConfig c;
  c.uav = u.id;
  c.role = u.role;
  c.strategy = strategy;
  c.duration = s.duration;
  c.X_WA = s.arena.X_WA();
  c.arena_size = s.arena.size;
  const Pose& X = c.X_WA;
  c.landing_spot_W = X.apply(Vec3(u.start.x(), u.start.y(), 0));
  c.zone_center_W = X.apply(Vec3(s.arena.takeoff_zone.center.x(), s.arena.takeoff_zone.center.y(), 0));
  c.ball_radius = s.target.ball.diameter / 2;
  c.tether = s.target.ball.tether;
  c.balloon_radius = s.balloons.diameter / 2;
  c.balloon_count = static_cast<int>(s.balloons.positions.size());
  c.pole_height = s.balloons.pole_height;
  c.arm_reach = s.vehicle.arm_reach;
  c.velocity_rise = s.vehicle.velocity_rise;
  c.hand_tilt_down = s.cameras.hand.tilt_down;
  if (s.cameras.hand.rate > 0) c.hand_frame_dt = 1.0 / s.cameras.hand.rate;
  c.arm_drop = -s.vehicle.arm_height;
  c.max_speed = s.vehicle.max_speed;
  const double hy = s.arena.size.y() / 2 - kScanInset;
  const double side = index % 2 == 0 ? -1.0 : 1.0;
  // The ball hangs below the path's centre height: scan at that height.
  const double z = std::clamp(s.target.path.center.z() - s.target.ball.tether, 3.0, s.arena.size.z() - 3.0);
  const double hx = std::min(kScanHalfLength, s.arena.size.x() / 2 - kScanInset);
  c.scan_W = {X.apply(Vec3(-hx, side * hy, z)), X.apply(Vec3(hx, side * hy, z))};
  c.scan_facing_W = X.R * Vec3(0, -side, 0);
  c.standby_W = X.apply(Vec3(side * 12.0, side * hy * 0.6, z));
  c.priority_base = index;
  // Lawn-mower rows along the arena's length.
  const double lx = s.arena.size.x() / 2 - kLawnmowerInset, ly = s.arena.size.y() / 2 - kLawnmowerInset;
  int row = 0;
  for (double y = -ly; y <= ly + 1e-9; y += kLawnmowerSpacing, ++row) {
    const double a = row % 2 == 0 ? -lx : lx;
    c.lawnmower_W.push_back(X.apply(Vec3(a, y, kLawnmowerAltitude)));
    c.lawnmower_W.push_back(X.apply(Vec3(-a, y, kLawnmowerAltitude)));
  }
  return c;
}

}  // namespace interceptor
