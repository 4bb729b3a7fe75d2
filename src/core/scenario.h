// The scenario: everything a mission is run from, as typed structs with the defaults of the
// paper's Table 1 and Section 7 (arena 100 x 60 x 20 m yawed 18 deg, five 0.6 m balloons on
// 1.5 m poles, a 0.10 m / 60 g ball on a 1.45 m tether, 3 m/s for 7 minutes then 7 m/s, two
// grabbers and a popper, 15 minutes).
//
// Angles are degrees in files and radians here. Positions in the file are in the arena frame A
// (x along the arena's length, y along its width, z up, origin on the ground at the centre);
// Arena::X_WA() places A in the world frame W (ENU).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/figure_eight.h"
#include "core/frames.h"

namespace interceptor {

struct TakeoffZone {
  Vec2 center = {0, 0};  // [m] in A
  Vec2 size = {10, 10};  // [m] along A x, y
  bool Contains(const Vec2& p_A, double margin = 0) const;
};

struct ArenaConfig {
  Vec3 size = {100, 60, 20};   // [m] length (A x), width (A y), height
  double yaw_from_north = 0;   // [rad] heading of A x, clockwise from north
  TakeoffZone takeoff_zone;
  // Pose of A in W: rotation about z so that A x points along yaw_from_north.
  Pose X_WA() const;
  bool Contains(const Vec3& p_A, double margin = 0) const;
};

struct SpeedSegment {
  double until = 0;  // [s] this speed holds until this time
  double speed = 0;  // [m/s]
};

struct BallConfig {
  double diameter = 0.10;      // [m]
  double mass = 0.06;          // [kg]
  double tether = 1.45;        // [m]
  double release_force = 4.0;  // [N] magnetic link breaks above this
};

struct TargetConfig {
  FigureEightParams path;  // centre in A; orientation relative to A
  std::vector<SpeedSegment> speed_schedule = {{420, 3}, {900, 7}};
  BallConfig ball;
  // Speed at time t [m/s]: the first segment whose `until` is after t; the last one after that.
  double SpeedAt(double t) const;
};

struct BalloonsConfig {
  int count = 5;
  double diameter = 0.6;     // [m]
  double pole_height = 1.5;  // [m]
  bool random = false;       // positions drawn from the scenario seed at load time
  std::vector<Vec2> positions;  // [m] in A; resolved when random
};

struct WindConfig {
  Vec3 mean = Vec3::Zero();  // [m/s] in W
  double gust = 0;           // [m/s] amplitude of gusts
};

enum class UavRole { kGrabber, kPopper };
const char* ToString(UavRole role);

struct UavConfig {
  std::string id;
  UavRole role = UavRole::kGrabber;
  Vec2 start = {0, 0};  // [m] in A
};

enum class FaultKind { kDead, kCommLoss, kCameraBlackout };
const char* ToString(FaultKind kind);

struct FaultConfig {
  double at = 0;                 // [s]
  std::optional<double> until;   // [s]; none = to the end
  std::string uav;               // empty = every UAV (comm_loss of the master, for one)
  FaultKind kind = FaultKind::kDead;
};

struct Scenario {
  std::string name = "challenge1";
  std::uint64_t seed = 1;
  double duration = 900;  // [s]
  ArenaConfig arena;
  TargetConfig target;
  BalloonsConfig balloons;
  WindConfig wind;
  std::vector<UavConfig> uavs;
  std::vector<FaultConfig> faults;

  const UavConfig* FindUav(const std::string& id) const;
};

// The embedded default scenario (config/challenge1.yaml compiled into the binary).
const char* DefaultScenarioYaml();

// Parses and validates a scenario. `source_name` names the input in error messages.
// Throws InputError whose message holds one line per problem: FILE:LINE:COL: key.path: what.
Scenario LoadScenarioFromString(const std::string& yaml, const std::string& source_name);
// Reads FILE and calls LoadScenarioFromString; a missing or unreadable file is an InputError.
Scenario LoadScenarioFromFile(const std::string& path);
Scenario LoadDefaultScenario();

// The resolved scenario (defaults filled in, random draws made) as YAML that loads back to the
// same scenario.
std::string ScenarioToYaml(const Scenario& scenario);

}  // namespace interceptor
