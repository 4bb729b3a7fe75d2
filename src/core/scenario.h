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
  Vec3 size = {100, 60, 20};  // [m] length (A x), width (A y), height
  double yaw_from_north = 0;  // [rad] heading of A x, clockwise from north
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
  double diameter = 0.6;        // [m]
  double pole_height = 1.5;     // [m]
  bool random = false;          // positions drawn from the scenario seed at load time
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

enum class FaultKind { kDead, kCommLoss, kCameraBlackout, kVehicleLinkLoss };
const char* ToString(FaultKind kind);

struct FaultConfig {
  double at = 0;                // [s]
  std::optional<double> until;  // [s]; none = to the end
  std::string uav;              // empty = every UAV (comm_loss of the master, for one)
  FaultKind kind = FaultKind::kDead;
};

// The largest camera image the loader accepts, each side [px]. The simulator sizes its offscreen
// buffer to the scenario's largest camera (sim::World), and tests/sim/render_test.cc renders
// one frame of this size.
inline constexpr int kMaxCameraPx = 4096;

struct CameraConfig {
  int width = 640;       // [px]
  int height = 480;      // [px]
  double hfov = 1.745;   // [rad] horizontal field of view
  double rate = 10;      // [Hz]
  double tilt_down = 0;  // [rad] below the horizon (gimbal) or below body x (fixed mounts)
};

// What the simulator does to the pictures on request, so that perception is tested under it.
struct StressConfig {
  double noise_sigma = 0;    // [8-bit levels] Gaussian sensor noise per pixel and channel
  bool motion_blur = false;  // blur along the image motion of the camera's rotation ...
  double exposure = 0.01;    // [s] ... during this exposure
  bool glare = false;        // a low sun in the scene: glare and lens-flare ghosts when in view
  int distractors = 0;       // yellow and green objects on the ground (half each)
};

struct CamerasConfig {
  // The eye-in-hand camera at the end effector, looking along the manipulator.
  CameraConfig hand{1280, 720, 1.2217304763960306, 30, 0};
  // The exploration camera on a roll/pitch-stabilised gimbal that follows the vehicle's yaw.
  CameraConfig gimbal{640, 480, 1.7453292519943295, 10, 0.17453292519943295};
  // The downward landing camera.
  CameraConfig down{320, 240, 1.5707963267948966, 5, 1.5707963267948966};
  StressConfig stress;
};

// The interceptor airframe and its autopilot's limits (M600-class by default).
struct VehicleConfig {
  double mass = 10;                          // [kg]
  double max_speed = 30 / 3.6;               // [m/s] horizontal: the challenge's 30 km/h cap
  double max_climb = 3;                      // [m/s]
  double max_descent = 2;                    // [m/s]
  double max_tilt = 0.6108652381980153;      // [rad] 35 deg
  double max_yaw_rate = 1.5707963267948966;  // [rad/s] 90 deg/s
  double velocity_rise = 1.0;                // [s] time for a velocity step to reach 90 %
  double arm_reach = 0.7;                    // [m] end effector from the centre of mass, extended
  // The grabber's basket: its effective radius (half its mouth), and the height of the
  // manipulator's axis above the centre of mass, which carries the basket's centre; the basket's
  // bottom (arm_height - gripper_radius) must stay above the skids. The paper sized its gripper
  // at 0.2 m for 5 deg of misalignment at 0.5 m; our grabs meet the ball up to 0.25 m off the
  // basket's axis (campaign ball_contact events), hence 0.3 m.
  double gripper_radius = 0.3;   // [m]
  double arm_height = 0.06;      // [m]
  double command_timeout = 0.5;  // [s] an older command makes the vehicle hold
};

// A quantity drawn uniformly from [lo, hi] (each component of a vector on its own).
struct RandomRange {
  double lo = 0, hi = 0;
  bool operator==(const RandomRange&) const = default;
};
template <int N>
struct RandomBox {
  Eigen::Matrix<double, N, 1> lo = Eigen::Matrix<double, N, 1>::Zero(), hi = Eigen::Matrix<double, N, 1>::Zero();
  bool operator==(const RandomBox&) const = default;
};
struct SpeedScheduleDraw {
  RandomRange slow{2.5, 4.0};  // [m/s] until switch_s, rounded to 0.1
  RandomRange fast{6.0, 8.0};  // [m/s] after it, to the end
  double switch_s = 420;       // [s]
  bool operator==(const SpeedScheduleDraw&) const = default;
};
struct WindDraw {
  RandomRange speed{0, 3};   // [m/s] of the mean wind, in a direction drawn uniformly
  RandomRange gust{0, 1.5};  // [m/s]
  bool operator==(const WindDraw&) const = default;
};

// What `campaign --randomize` draws around the scenario: the file's `randomize:` block, each
// quantity by its dotted name. An empty optional keeps the base scenario's value (`keep` in the
// file); a quantity the block does not name is drawn as below, today's distribution.
struct RandomizeConfig {
  std::optional<std::vector<PathShape>> shapes = std::vector<PathShape>{PathShape::kLemniscate, PathShape::kRacetrack};
  std::optional<RandomRange> length = RandomRange{44, 64};  // [m] (a racetrack at least 2.1 widths)
  std::optional<RandomRange> width = RandomRange{14, 22};   // [m]
  std::optional<RandomBox<3>> center = RandomBox<3>{Vec3(-6, -4, 8.5), Vec3(6, 4, 12)};  // [m] in A
  // [deg] yaw, pitch, roll of the path's plane
  std::optional<RandomBox<3>> orientation_deg = RandomBox<3>{Vec3(-25, -8, -8), Vec3(25, 8, 8)};
  std::optional<SpeedScheduleDraw> speed_schedule = SpeedScheduleDraw{};
  bool balloons_random = true;  // new positions from the seed (false: the base's)
  std::optional<WindDraw> wind = WindDraw{};
  std::optional<double> start_jitter = 0.7;  // [m] each UAV's start moved up to this in x and y
  bool operator==(const RandomizeConfig&) const = default;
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
  CamerasConfig cameras;
  VehicleConfig vehicle;
  RandomizeConfig randomize;

  const UavConfig* FindUav(const std::string& id) const;
};

// The embedded default scenario (config/challenge1.yaml compiled into the binary).
const char* DefaultScenarioYaml();

// Parses and validates a scenario. `source_name` names the input in error messages.
// Throws InputError whose message holds one line per problem: FILE:LINE:COL: key.path: what.
Scenario LoadScenarioFromString(const std::string& yaml, const std::string& source_name);
// Checks the consistency and geometry of a scenario built in code (and draws random balloons,
// as loading does). Throws InputError as LoadScenarioFromString does.
void ValidateScenario(Scenario& scenario, const std::string& source_name);
// Reads FILE and calls LoadScenarioFromString; a missing or unreadable file is an InputError.
Scenario LoadScenarioFromFile(const std::string& path);
Scenario LoadDefaultScenario();

// The resolved scenario (defaults filled in, random draws made) as YAML that loads back to the
// same scenario.
std::string ScenarioToYaml(const Scenario& scenario);

}  // namespace interceptor
