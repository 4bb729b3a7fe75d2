// The simulated arena: MuJoCo physics at 250 Hz, the target driven along its path, the ball on
// its tether and magnetic link, swaying balloons, wind, interceptors flown by the autopilot
// emulation, contact events and ground truth. It knows the scenario (core) and nothing of the
// autonomy: the runner hands it VehicleCommands and reads VehicleStates, events and truth.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "core/camera_model.h"
#include "core/rng.h"
#include "core/scenario.h"
#include "core/vehicle.h"
#include "sim/autopilot.h"

struct mjModel_;
struct mjData_;

namespace interceptor::sim {

struct SimOptions {
  // [s] 250 Hz (docs/results.md: the 200-mission campaign of seeds 30000-30199 at 500 and at 250 Hz)
  double physics_dt = 0.004;
  bool render_net = true;
};

// One discrete happening, as the run folder's events.jsonl records it.
struct SimEvent {
  SimEvent() = default;
  SimEvent(double t_, std::string kind_, std::string uav_ = "", std::string other_ = "")
      : t(t_), kind(std::move(kind_)), uav(std::move(uav_)), other(std::move(other_)) {}
  double t = 0;          // [s]
  std::string kind;      // ball_in_basket, balloon_burst, ball_contact, ball_released, ball_dropped, uav_collision,
                         // net_contact, crash, landing, takeoff, geofence_breach, fault
  std::string uav;       // the vehicle concerned ("" for none)
  std::string other;     // the other party (a UAV id, "target", a net wall, a fault kind)
  int index = -1;        // balloon index for pop
  bool in_zone = false;  // landing inside the take-off zone
  double value = 0;      // a number that goes with it (contact speed, force)
};

struct BodyTruth {
  Vec3 p_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();
  Mat3 R_WB = Mat3::Identity();
};

struct GroundTruth {
  double t = 0;
  BodyTruth target;
  BodyTruth ball;
  bool ball_attached = true;  // the magnetic link holds
  bool ball_in_basket = false;
  std::string ball_holder;  // UAV whose basket holds the ball
  std::map<std::string, BodyTruth> uavs;
  std::vector<Vec3> balloons_W;  // balloon centres
  std::vector<bool> balloon_popped;
  double target_path_s = 0;  // [m] arc length travelled along the path
};

enum class CameraKind { kHand, kGimbal, kDown };
inline constexpr std::array<CameraKind, 3> kCameraKinds = {CameraKind::kHand, CameraKind::kGimbal, CameraKind::kDown};
const char* ToString(CameraKind k);
std::optional<CameraKind> ParseCameraKind(std::string_view name);  // "hand", "gimbal", "down"
const CameraConfig& CameraConfigOf(const Scenario& s, CameraKind k);

// RAII owner of a compiled MuJoCo model and its data.
class MujocoModel {
 public:
  // Compiles MJCF text; throws InputError with MuJoCo's message when it does not compile.
  explicit MujocoModel(const std::string& mjcf);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;
  mjModel_* m() const { return m_; }
  mjData_* d() const { return d_; }

 private:
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
};

class World {
 public:
  World(const Scenario& scenario, const SimOptions& options = {});
  ~World();

  // Steps physics until `dt` more seconds have passed.
  void Advance(double dt);
  double time() const;
  double physics_dt() const { return options_.physics_dt; }  // [s] one physics step

  void SetCommand(const std::string& uav, const VehicleCommand& cmd);
  VehicleState State(const std::string& uav) const;
  const GroundTruth& Truth() const { return truth_; }
  std::vector<SimEvent> TakeEvents();

  // Camera pose X_WC (optical frame C) of a UAV's camera now, from the vehicle's pose and mount.
  Pose CameraPose(const std::string& uav, CameraKind kind) const;
  CameraIntrinsics Intrinsics(CameraKind kind) const;
  // True when nothing but `ignore_body_name`'s subtree lies between two points (mj_ray).
  bool LineOfSightClear(const Vec3& from_W, const Vec3& to_W, const std::string& exclude_uav,
                        const std::string& target_body) const;

  // Faults that act on the vehicle: dead (its autopilot lands it and it takes no more commands).
  // The scenario's `dead` faults are applied by Advance at their time; KillVehicle applies one now.
  void KillVehicle(const std::string& uav);
  // True while a scenario `camera_blackout` fault covers this UAV's cameras.
  bool CameraBlackout(const std::string& uav) const;

  // Test hooks that a scripted scenario needs.
  void SetTargetFrozen(bool frozen) { target_frozen_ = frozen; }
  // Puts a UAV at p_W facing yaw, at rest, armed in the air, its manipulator out or in.
  void PlaceUav(const std::string& uav, const Vec3& p_W, double yaw, bool arm_extended);
  // Loads a vehicle with (factor - 1) times its mass at its centre of mass (a grabbed load): its
  // weight and inertia act on the airframe as forces; the autopilot still flies the nominal mass.
  void SetMassScale(const std::string& uav, double factor);
  // A steady external force on the ball [N] in W (until changed), for link tests.
  void SetBallExternalForce(const Vec3& f_W) { ball_external_force_ = f_W; }
  bool LimitSwitch(const std::string& uav) const;

  const Scenario& scenario() const { return scenario_; }
  const std::string& mjcf() const { return mjcf_; }
  // The compiled model is constant once built: what changes while the mission runs (balloons
  // popped, basket gates closed, loads carried) lives in mjData or in the world. The magnet's
  // equality is the exception: MuJoCo 2.2 keeps an equality's activation only in mjModel
  // (eq_active; mjData has it from 3.0 on), so the release writes it there.
  MujocoModel& model() { return *model_; }
  // A geom that is not there now: a popped balloon, or a basket's gate while it is open. It makes
  // no contact (the world's contact filter), casts no ray and is not rendered.
  bool GeomGone(int geom) const;
  // A net's wall or ceiling and a geom whose bounding sphere is farther from it than the pair's
  // margins: no contact can come of it, and MuJoCo's narrow phase (libccd's MPR for the rotors'
  // cylinders against a box) is spared. The nets' own bounding spheres span the arena, so
  // MuJoCo's sphere test passes every pair with them. Exact: world_test checks that the contacts
  // are those MuJoCo finds without it.
  bool NetOutOfReach(int g1, int g2) const;
  // Whether the pair makes no contact now: MuJoCo's built-in rule (bitmasks, one weld, parent and
  // child), a geom gone, or a net out of reach. The world's contact filter (MuJoCo asks it of every
  // geom pair its broad phase finds); the built-in rule is looked up, built once from the model.
  bool ContactRefused(int g1, int g2) const;
  const std::vector<std::string>& uav_ids() const { return uav_ids_; }

 private:
  struct Uav;
  void Step();
  void ApplyScenarioFaults();
  void DriveTarget(double dt);
  void ApplyEnvironment();
  void ApplyAutopilots(double dt);
  void BuildGeomTables();
  void ProcessContacts();
  void OnContact(int i);
  void OnBallTouch(int ball, int other, const double f6[6]);
  void OnBalloonTouch(int balloon, int other);
  void OnVehiclesTouch(int g1, int g2);
  void OnWorldTouch(int own, int other);
  void UpdateSwitches(size_t i);
  bool Debounce(int kind, int a, int b);
  void ApplyLoads();
  void UpdateTruth();
  void Emit(SimEvent e);
  Uav& Find(const std::string& id);
  const Uav& Find(const std::string& id) const;
  BodyTruth Body(int body_id) const;
  VehicleState MakeState(const Uav& u) const;

  Scenario scenario_;
  SimOptions options_;
  std::string mjcf_;
  std::unique_ptr<MujocoModel> model_;
  FigureEightPath path_;
  Pose X_WA_;
  Rng rng_;
  std::vector<std::unique_ptr<Uav>> uavs_;
  std::vector<std::string> uav_ids_;
  GroundTruth truth_;
  std::vector<SimEvent> events_;

  int target_body_ = -1, tether_body_ = -1, ball_body_ = -1, ball_geom_ = -1, ground_geom_ = -1;
  int target_mocap_ = -1, hook_point_mocap_ = -1, magnet_eq_ = -1;
  double hook_lag_per_speed_ = 0;  // [s] the hook's lag behind its point per unit speed
  std::vector<int> balloon_bodies_, balloon_geoms_;
  std::vector<Vec3> balloon_sway_dir_;
  std::vector<double> balloon_sway_phase_;
  std::vector<int> net_geoms_;
  // What each geom is, built once (ProcessContacts reads it at every physics step).
  struct GeomInfo {
    int owner = -1;    // the UAV (index) whose body subtree holds it; kTargetOwner; -1 none
    int balloon = -1;  // balloon index
    bool net = false, popper = false, skid = false, basket_bottom = false, gate = false;
  };
  static constexpr int kTargetOwner = -2;
  std::vector<GeomInfo> geoms_;
  enum class PairRule : std::uint8_t { kRefused, kAllowed, kWithNet };  // kWithNet: one of them a net
  std::vector<PairRule> pair_rules_;  // by g1 * ngeom + g2, MuJoCo's built-in rule and the nets
  std::vector<int> ray_geoms_;        // the geoms a line of sight can hit (mj_ray's rules for its groups)
  std::vector<bool> balloon_popped_;
  std::vector<double> step_switch_force_;  // per UAV, this physics step's contacts
  std::vector<bool> step_on_ground_;
  double target_s_ = 0;
  double target_speed_ = 0;  // [m/s] from the hover to the schedule's, at kTargetAccel
  bool target_frozen_ = false;
  double magnet_force_ = 0;
  bool ball_on_ground_ = false;
  Vec3 ball_external_force_ = Vec3::Zero();
  int magnet_over_steps_ = 0;
  std::string last_basket_touch_;
  double gust_phase_ = 0;
  Vec3 gust_dir_ = Vec3::UnitX();
  std::map<std::tuple<int, int, int>, double> last_pair_event_;  // debounce of contact events: (kind, a, b)
  std::vector<bool> fault_started_, fault_ended_;
};

}  // namespace interceptor::sim
