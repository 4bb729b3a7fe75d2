// What one UAV's mission needs to know, derived once from the scenario: places in W (scan lines,
// lawn-mower waypoints, standby and landing spots), sizes of the targets, the strategy and the
// time budget. The agent and the master both use it.
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"

namespace interceptor {

enum class GrabStrategy { kPursuit, kStandoff };
const char* ToString(GrabStrategy s);
bool ParseGrabStrategy(const std::string& text, GrabStrategy& s);

struct MissionConfig {
  std::string uav;
  UavRole role = UavRole::kGrabber;
  GrabStrategy strategy = GrabStrategy::kStandoff;
  double duration = 900;               // [s]
  double land_reserve = 90;            // [s] everyone lands this long before the end
  double takeoff_altitude = 5;         // [m]
  Vec3 landing_spot_W = Vec3::Zero();  // on the ground, where it took off
  Vec3 zone_center_W = Vec3::Zero();
  std::vector<Vec3> scan_W;  // grabbers: the horizontal scan line's two ends
  Vec3 scan_facing_W = Vec3::UnitX();
  Vec3 standby_W = Vec3::Zero();  // grab standby point
  std::vector<Vec3> lawnmower_W;  // popper: exploration waypoints
  double ball_radius = 0.05, tether = 1.45, balloon_radius = 0.3;
  int balloon_count = 5;  // balloons in the arena (the challenge says how many)
  double pole_height = 1.5;
  Vec3 arena_size = Vec3(100, 60, 20);
  Pose X_WA;
  double arm_reach = 0.7;           // [m] end effector ahead of the CoM
  double arm_drop = -0.06;          // [m] end effector below the CoM (negative: above it)
  double velocity_rise = 1.0;       // [s] the autopilot's velocity step reaches 90 % in this time
  double hand_tilt_down = 0;        // [rad] the hand camera's mounting below body x
  double hand_frame_dt = 1.0 / 30;  // [s] between the hand camera's frames while tracking, grabbing and popping
  double max_speed = 30 / 3.6;
  bool adaptive_control = true;  // Algorithm 4 on the command
  int priority_base = 0;         // tie-break between equal tasks
};

// One UAV's mission configuration. `index_in_role` spreads same-role UAVs over the arena.
MissionConfig MakeMissionConfig(const Scenario& s, const UavConfig& uav, int index_in_role, GrabStrategy strategy);

}  // namespace interceptor
