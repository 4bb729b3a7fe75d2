#include "sim/world.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/units.h"
#include "sim/mjcf.h"

namespace interceptor::sim {

namespace {
constexpr double kUavDrag = 0.6;                       // [N s/m] linear drag of an interceptor
constexpr double kBallDrag = 0.004;                    // [N s/m]
constexpr double kBalloonLift = 0.15;                  // [N] net lift of the gas above the skin's weight
constexpr double kBalloonSwayForce = 0.06;             // [N] amplitude of the sinusoidal sway
constexpr double kBalloonSwayHz = 0.25;                // [Hz]
constexpr double kGustHz = 0.1;                        // [Hz] gust cycle
constexpr int kMagnetOverSteps = 2;                    // steps over the release force before the link breaks
constexpr double kLimitSwitchLoad = 0.050 * kGravity;  // [N] 50 g on the switches
constexpr double kLimitSwitchFilter = 0.05;            // [s] low-pass on the switch force
constexpr double kGrabConfirm = 0.2;                   // [s] ball released and resting this long
constexpr double kHardLandingSpeed = 1.5;              // [m/s] skid touchdown faster than this is a crash
constexpr double kCrashTilt = 0.8;                     // [rad] lying on the ground at this tilt
constexpr double kContactDebounce = 1.0;               // [s] one event per pair per second
constexpr double kTakeoffAltitude = 0.5;               // [m] above which the vehicle is airborne
// [m/s^2] the target drone starts from the hover and changes speed at most this fast: the
// schedule's step from 3 to 7 m/s taken at once jerked the ball off its tether (4.15 N against
// the 4 N magnet, seed 30033 of the randomized campaign), as did a start at 6-8 m/s (7 of 100
// missions of config/scenarios/fast_target.yaml lost the ball at 8 ms; tests/sim/world_test.cc,
// World.TheTargetChangesSpeedAtItsAcceleration).
constexpr double kTargetAccel = 2.0;

// Debounce kinds of contact events.
enum PairEvent : int { kBallTouchEvent, kCollisionEvent, kNetEvent };

// The world whose model MuJoCo is running collision detection for on this thread (null outside
// the world's own calls into MuJoCo). MuJoCo's contact filter is one process-wide callback.
thread_local const World* g_colliding = nullptr;

// A scope in which MuJoCo's collision detection runs for `w`.
struct Colliding {
  explicit Colliding(const World& w) { g_colliding = &w; }
  ~Colliding() { g_colliding = nullptr; }
  Colliding(const Colliding&) = delete;
  Colliding& operator=(const Colliding&) = delete;
};

// MuJoCo 2.2's own filter (mj_contactFilter, which it does not export): the contype/conaffinity
// bitmasks, one welded body, and parent and child unless the model disables that.
bool BuiltinFilter(const mjModel* m, int g1, int g2) {
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) && !(m->geom_contype[g2] & m->geom_conaffinity[g1])) return true;
  const int weld1 = m->body_weldid[m->geom_bodyid[g1]], weld2 = m->body_weldid[m->geom_bodyid[g2]];
  if (weld1 == weld2) return true;
  const int parent1 = m->body_weldid[m->body_parentid[weld1]], parent2 = m->body_weldid[m->body_parentid[weld2]];
  const bool filter_parent = !(m->opt.disableflags & mjDSBL_FILTERPARENT) && weld1 && weld2;
  return filter_parent && (weld1 == parent2 || weld2 == parent1);
}

// 1: no contact between the geoms. The built-in rule, nothing with a geom that is gone, and no
// net with what is out of its reach.
int ContactFilter(const mjModel* m, mjData* /*d*/, int g1, int g2) {
  if (!g_colliding) return BuiltinFilter(m, g1, g2) ? 1 : 0;
  return g_colliding->ContactRefused(g1, g2) ? 1 : 0;
}
}  // namespace

const char* ToString(CameraKind k) {
  switch (k) {
    case CameraKind::kHand: return "hand";
    case CameraKind::kGimbal: return "gimbal";
    case CameraKind::kDown: return "down";
  }
  return "?";
}

std::optional<CameraKind> ParseCameraKind(std::string_view name) {
  for (CameraKind k : kCameraKinds)
    if (name == ToString(k)) return k;
  return std::nullopt;
}

const CameraConfig& CameraConfigOf(const Scenario& s, CameraKind k) {
  switch (k) {
    case CameraKind::kHand: return s.cameras.hand;
    case CameraKind::kGimbal: return s.cameras.gimbal;
    case CameraKind::kDown: return s.cameras.down;
  }
  return s.cameras.hand;
}

// ----- the model handle ------------------------------------------------------------------------

MujocoModel::MujocoModel(const std::string& mjcf) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "scenario.xml";
  INTERCEPTOR_CHECK(mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(mjcf.size())) == 0, "VFS full");
  const int idx = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[idx], mjcf.data(), mjcf.size());
  char error[1024] = "";
  m_ = mj_loadXML(kName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m_) throw InputError(std::string("the generated MuJoCo model does not compile: ") + error);
  d_ = mj_makeData(m_);
}

MujocoModel::~MujocoModel() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

// ----- one interceptor -------------------------------------------------------------------------

struct World::Uav {
  UavConfig cfg;
  int body = -1, arm_body = -1, qpos = -1, qvel = -1, actuator = -1;
  int basket_bottom = -1, basket_gate = -1, basket_slot_gate = -1, needles = -1;
  std::vector<int> poppers;  // geoms that pop a balloon: the needles, or the basket's walls
  std::vector<int> skids;
  std::unique_ptr<AutopilotEmulator> autopilot;
  VehicleCommand cmd;
  AutopilotOutput out;
  bool on_ground = true;
  bool was_armed = false;
  bool airborne_reported = false;
  bool crashed = false;
  bool dead = false;
  double switch_force = 0;  // [N] filtered
  double grab_since = -1;
  bool grab_reported = false;
  bool gate_closed = false;
  double min_vz_on_touch = 0;
  double load_kg = 0;                 // a carried load at the centre of mass (SetMassScale)
  Vec3 load_v_prev_W = Vec3::Zero();  // the velocity a step ago, for the load's inertial force
};

namespace {
// The offscreen buffer's size: the widest and the tallest of the scenario's cameras.
Eigen::Vector2i LargestCamera(const Scenario& s) {
  Eigen::Vector2i px(1, 1);
  for (const CameraConfig* c : {&s.cameras.hand, &s.cameras.gimbal, &s.cameras.down})
    px = px.cwiseMax(Eigen::Vector2i(c->width, c->height));
  return px;
}
}  // namespace

World::World(const Scenario& scenario, const SimOptions& options)
    : scenario_(scenario),
      options_(options),
      mjcf_(BuildMjcf(scenario, MjcfOptions{options.physics_dt, options.render_net, LargestCamera(scenario).x(),
                                            LargestCamera(scenario).y()})),
      model_(std::make_unique<MujocoModel>(mjcf_)),
      path_(scenario.target.path),
      X_WA_(scenario.arena.X_WA()),
      rng_(Rng(scenario.seed).Fork("world")) {
  mjModel* m = model_->m();
  const auto id = [m](int type, const std::string& name) {
    const int i = mj_name2id(m, type, name.c_str());
    INTERCEPTOR_CHECK(i >= 0, name.c_str());
    return i;
  };
  target_body_ = id(mjOBJ_BODY, names::kTarget);
  target_mocap_ = m->body_mocapid[target_body_];
  hook_point_mocap_ = m->body_mocapid[id(mjOBJ_BODY, names::kHookPoint)];
  {
    // MuJoCo's floor on a soft constraint's time constant is two steps.
    const int hook = id(mjOBJ_EQUALITY, names::kHook);
    hook_lag_per_speed_ = 2 * std::max(m->eq_solref[mjNREF * hook], 2 * m->opt.timestep);
  }
  tether_body_ = id(mjOBJ_BODY, names::kTether);
  ball_body_ = id(mjOBJ_BODY, names::kBall);
  ball_geom_ = id(mjOBJ_GEOM, names::kBallGeom);
  ground_geom_ = id(mjOBJ_GEOM, names::kGround);
  magnet_eq_ = id(mjOBJ_EQUALITY, names::kMagnet);
  for (const char* wall : {"net/north", "net/south", "net/east", "net/west", "net/ceiling"})
    net_geoms_.push_back(id(mjOBJ_GEOM, wall));
  for (size_t i = 0; i < scenario.balloons.positions.size(); ++i) {
    balloon_bodies_.push_back(id(mjOBJ_BODY, names::Balloon(static_cast<int>(i))));
    balloon_geoms_.push_back(id(mjOBJ_GEOM, names::BalloonGeom(static_cast<int>(i))));
    const double a = rng_.Uniform(0, 2 * std::numbers::pi);
    balloon_sway_dir_.push_back(Vec3(std::cos(a), std::sin(a), 0));
    balloon_sway_phase_.push_back(rng_.Uniform(0, 2 * std::numbers::pi));
  }
  gust_phase_ = rng_.Uniform(0, 2 * std::numbers::pi);
  const double ga = rng_.Uniform(0, 2 * std::numbers::pi);
  gust_dir_ = Vec3(std::cos(ga), std::sin(ga), 0);

  for (const UavConfig& c : scenario.uavs) {
    auto u = std::make_unique<Uav>();
    u->cfg = c;
    u->body = id(mjOBJ_BODY, names::Uav(c.id));
    u->arm_body = id(mjOBJ_BODY, names::UavArm(c.id));
    const int free = id(mjOBJ_JOINT, names::UavFree(c.id));
    u->qpos = m->jnt_qposadr[free];
    u->qvel = m->jnt_dofadr[free];
    u->actuator = id(mjOBJ_ACTUATOR, names::UavArmActuator(c.id));
    if (c.role == UavRole::kGrabber) {
      u->basket_bottom = id(mjOBJ_GEOM, names::BasketBottom(c.id));
      u->basket_gate = id(mjOBJ_GEOM, names::BasketGate(c.id));
      u->basket_slot_gate = id(mjOBJ_GEOM, names::BasketSlotGate(c.id));
      for (const char* part :
           {"basket_back", "basket_bottom", "basket_lid", "basket_lip", "basket_side0", "basket_side1"})
        u->poppers.push_back(id(mjOBJ_GEOM, "uav/" + c.id + "/" + part));
    } else {
      u->needles = id(mjOBJ_GEOM, names::Needles(c.id));
      u->poppers.push_back(u->needles);
    }
    for (int k = 0; k < 2; ++k) u->skids.push_back(id(mjOBJ_GEOM, "uav/" + c.id + "/skid" + std::to_string(k)));
    const Mat3 J = Eigen::Vector3d(m->body_inertia[3 * u->body], m->body_inertia[3 * u->body + 1],
                                   m->body_inertia[3 * u->body + 2])
                       .asDiagonal();
    u->autopilot = std::make_unique<AutopilotEmulator>(scenario.vehicle, J);
    uav_ids_.push_back(c.id);
    uavs_.push_back(std::move(u));
  }
  BuildGeomTables();
  mjcb_contactfilter = ContactFilter;
  const Colliding colliding(*this);
  mj_forward(m, model_->d());
  DriveTarget(0);
  mj_forward(m, model_->d());
  UpdateTruth();
}

void World::BuildGeomTables() {
  const mjModel* m = model_->m();
  geoms_.assign(static_cast<size_t>(m->ngeom), GeomInfo{});
  for (int g = 0; g < m->ngeom; ++g) {
    for (int b = m->geom_bodyid[g]; b > 0 && geoms_[static_cast<size_t>(g)].owner == -1; b = m->body_parentid[b]) {
      if (b == target_body_) geoms_[static_cast<size_t>(g)].owner = kTargetOwner;
      for (size_t i = 0; i < uavs_.size(); ++i)
        if (uavs_[i]->body == b) geoms_[static_cast<size_t>(g)].owner = static_cast<int>(i);
    }
  }
  for (const int g : net_geoms_) geoms_[static_cast<size_t>(g)].net = true;
  const auto n = static_cast<size_t>(m->ngeom);
  pair_rules_.assign(n * n, PairRule::kRefused);
  for (size_t g1 = 0; g1 < n; ++g1)
    for (size_t g2 = 0; g2 < n; ++g2)
      if (!BuiltinFilter(m, static_cast<int>(g1), static_cast<int>(g2)))
        pair_rules_[g1 * n + g2] = geoms_[g1].net != geoms_[g2].net ? PairRule::kWithNet : PairRule::kAllowed;
  for (size_t i = 0; i < balloon_geoms_.size(); ++i)
    geoms_[static_cast<size_t>(balloon_geoms_[i])].balloon = static_cast<int>(i);
  for (const auto& u : uavs_) {
    for (const int g : u->poppers) geoms_[static_cast<size_t>(g)].popper = true;
    for (const int g : u->skids) geoms_[static_cast<size_t>(g)].skid = true;
    if (u->basket_bottom < 0) continue;
    geoms_[static_cast<size_t>(u->basket_bottom)].basket_bottom = true;
    geoms_[static_cast<size_t>(u->basket_gate)].gate = true;
    geoms_[static_cast<size_t>(u->basket_slot_gate)].gate = true;
  }
  // Lines of sight pass the baskets and needles (group 2), the net and the thin tether (3), and
  // what is invisible.
  constexpr std::array<bool, mjNGROUP> kRayGroups = {true, true, false, false, true, true};
  for (int g = 0; g < m->ngeom; ++g) {
    const int mat = m->geom_matid[g];
    const float alpha = mat < 0 ? m->geom_rgba[4 * g + 3] : m->mat_rgba[4 * mat + 3];
    const bool plane = m->geom_type[g] == mjGEOM_PLANE;
    const bool group = kRayGroups[static_cast<size_t>(std::clamp(m->geom_group[g], 0, mjNGROUP - 1))];
    if (alpha != 0 && (plane || group)) ray_geoms_.push_back(g);
  }
  balloon_popped_.assign(balloon_geoms_.size(), false);
  step_switch_force_.assign(uavs_.size(), 0.0);
  step_on_ground_.assign(uavs_.size(), false);
}

bool World::GeomGone(int geom) const {
  const GeomInfo& g = geoms_[static_cast<size_t>(geom)];
  if (g.balloon >= 0) return balloon_popped_[static_cast<size_t>(g.balloon)];
  return g.gate && !uavs_[static_cast<size_t>(g.owner)]->gate_closed;
}

bool World::ContactRefused(int g1, int g2) const {
  const PairRule rule = pair_rules_[static_cast<size_t>(g1) * geoms_.size() + static_cast<size_t>(g2)];
  if (rule == PairRule::kRefused || GeomGone(g1) || GeomGone(g2)) return true;
  return rule == PairRule::kWithNet && NetOutOfReach(g1, g2);
}

bool World::NetOutOfReach(int g1, int g2) const {
  const bool net1 = geoms_[static_cast<size_t>(g1)].net, net2 = geoms_[static_cast<size_t>(g2)].net;
  if (net1 == net2) return false;
  const int net = net1 ? g1 : g2, other = net1 ? g2 : g1;
  const mjModel* m = model_->m();
  const mjData* d = model_->d();
  const double reach = m->geom_rbound[other];
  if (!(reach > 0)) return false;  // a plane: unbounded
  // The other geom's centre in the box's frame (geom_xmat is row-major R_WG), and its distance
  // outside the box.
  const double* c = d->geom_xpos + 3 * net;
  const double* R = d->geom_xmat + 9 * net;
  const double* size = m->geom_size + 3 * net;
  const double* p = d->geom_xpos + 3 * other;
  double outside2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double local = R[k] * (p[0] - c[0]) + R[3 + k] * (p[1] - c[1]) + R[6 + k] * (p[2] - c[2]);
    const double gap = std::abs(local) - size[k];
    if (gap > 0) outside2 += gap * gap;
  }
  const double margin = m->geom_margin[net] + m->geom_margin[other] + 1e-6;
  return outside2 > (reach + margin) * (reach + margin);
}

World::~World() = default;

double World::time() const { return model_->d()->time; }

World::Uav& World::Find(const std::string& id) {
  for (auto& u : uavs_)
    if (u->cfg.id == id) return *u;
  INTERCEPTOR_CHECK(false, ("unknown UAV " + id).c_str());
  return *uavs_.front();
}
const World::Uav& World::Find(const std::string& id) const { return const_cast<World*>(this)->Find(id); }

void World::SetCommand(const std::string& uav, const VehicleCommand& cmd) {
  Uav& u = Find(uav);
  if (!u.dead) u.cmd = cmd;
}

void World::KillVehicle(const std::string& uav) {
  Uav& u = Find(uav);
  if (u.dead) return;
  u.dead = true;
  u.autopilot->Kill();
  Emit({time(), "fault", uav, "dead"});
}

BodyTruth World::Body(int b) const {
  const mjModel* m = model_->m();
  const mjData* d = model_->d();
  BodyTruth t;
  t.p_W = Vec3(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  t.R_WB = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_BODY, b, vel, 0);  // [angular; linear] at the body origin, world axes
  t.v_W = Vec3(vel[3], vel[4], vel[5]);
  return t;
}

VehicleState World::MakeState(const Uav& u) const {
  const mjData* d = model_->d();
  VehicleState s;
  s.stamp = d->time;
  const BodyTruth b = Body(u.body);
  s.p_W = b.p_W;
  s.R_WB = b.R_WB;
  s.v_W = Vec3(d->qvel[u.qvel], d->qvel[u.qvel + 1], d->qvel[u.qvel + 2]);
  s.w_B = Vec3(d->qvel[u.qvel + 3], d->qvel[u.qvel + 4], d->qvel[u.qvel + 5]);
  s.yaw = std::atan2(s.R_WB(1, 0), s.R_WB(0, 0));
  s.armed = u.autopilot->armed();
  s.airborne = !u.on_ground;
  const mjModel* m = model_->m();
  const int arm_joint = m->body_jntadr[u.arm_body];
  s.arm_extended = d->qpos[m->jnt_qposadr[arm_joint]] > 0.9 * AirframeGeometry::kArmStroke;
  s.limit_switch = u.switch_force >= kLimitSwitchLoad;
  s.dead = u.dead;
  return s;
}

VehicleState World::State(const std::string& uav) const { return MakeState(Find(uav)); }

bool World::LimitSwitch(const std::string& uav) const { return Find(uav).switch_force >= kLimitSwitchLoad; }

void World::Emit(SimEvent e) { events_.push_back(std::move(e)); }

std::vector<SimEvent> World::TakeEvents() {
  std::vector<SimEvent> out;
  out.swap(events_);
  return out;
}

// ----- stepping ------------------------------------------------------------------------------

void World::ApplyScenarioFaults() {
  fault_started_.resize(scenario_.faults.size(), false);
  fault_ended_.resize(scenario_.faults.size(), false);
  const double t = time();
  for (size_t i = 0; i < scenario_.faults.size(); ++i) {
    const FaultConfig& f = scenario_.faults[i];
    if (!fault_started_[i] && t >= f.at) {
      fault_started_[i] = true;
      if (f.kind == FaultKind::kDead)
        KillVehicle(f.uav);
      else if (f.kind == FaultKind::kCameraBlackout)
        Emit({t, "fault", f.uav, "camera_blackout"});
    }
    if (fault_started_[i] && !fault_ended_[i] && f.until && t >= *f.until) {
      fault_ended_[i] = true;
      if (f.kind == FaultKind::kCameraBlackout) Emit({t, "fault_cleared", f.uav, "camera_blackout"});
    }
  }
}

bool World::CameraBlackout(const std::string& uav) const {
  const double t = time();
  for (const FaultConfig& f : scenario_.faults)
    if (f.kind == FaultKind::kCameraBlackout && f.uav == uav && t >= f.at && (!f.until || t < *f.until)) return true;
  return false;
}

void World::Advance(double dt) {
  ApplyScenarioFaults();
  const int steps = std::max(1, static_cast<int>(std::lround(dt / options_.physics_dt)));
  for (int i = 0; i < steps; ++i) Step();
  UpdateTruth();
}

void World::DriveTarget(double dt) {
  mjData* d = model_->d();
  const double goal = scenario_.target.SpeedAt(d->time);
  target_speed_ += std::clamp(goal - target_speed_, -kTargetAccel * dt, kTargetAccel * dt);
  const double speed = target_frozen_ ? 0.0 : target_speed_;
  target_s_ += speed * dt;
  const Vec3 p_W = X_WA_.apply(path_.Position(target_s_));
  const Vec3 t_W = X_WA_.R * path_.Tangent(target_s_);
  const double yaw = std::atan2(t_W.y(), t_W.x());
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * target_mocap_ + k] = p_W[k];
  QuatToMujoco(Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())), d->mocap_quat + 4 * target_mocap_);
  // The hook's point ahead by the hook's steady lag (2 x its time constant x the speed), so that
  // the hook rides on the drone: Engagement.TetheredBallModelFollowsTheSimulatedBall.
  const Vec3 lead_W = hook_lag_per_speed_ * speed * t_W;
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * hook_point_mocap_ + k] = p_W[k] + lead_W[k];
}

void World::ApplyEnvironment() {
  mjData* d = model_->d();
  std::fill(d->xfrc_applied, d->xfrc_applied + 6 * model_->m()->nbody, 0.0);
  const double t = d->time;
  const Vec3 wind = scenario_.wind.mean +
                    scenario_.wind.gust * std::sin(2 * std::numbers::pi * kGustHz * t + gust_phase_) * gust_dir_;
  const auto push = [d](int body, const Vec3& f) {
    for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * body + k] += f[k];
  };
  for (const auto& u : uavs_) {
    const Vec3 v(d->qvel[u->qvel], d->qvel[u->qvel + 1], d->qvel[u->qvel + 2]);
    if (!u->on_ground) push(u->body, kUavDrag * (wind - v));
  }
  const BodyTruth ball = Body(ball_body_);
  push(ball_body_, kBallDrag * (wind - ball.v_W) + ball_external_force_);
  const mjModel* m = model_->m();
  for (size_t i = 0; i < balloon_bodies_.size(); ++i) {
    if (balloon_popped_[i]) continue;
    const double sway =
        kBalloonSwayForce * std::sin(2 * std::numbers::pi * kBalloonSwayHz * t + balloon_sway_phase_[i]);
    const double weight = m->body_mass[balloon_bodies_[i]] * kGravity;
    // Lift acts at the balloon's centre (the geom), sway and wind too: it floats above its pole.
    const int b = balloon_bodies_[i];
    const Vec3 f = Vec3(0, 0, weight + kBalloonLift) + sway * balloon_sway_dir_[i] + 0.02 * wind;
    // xfrc_applied acts at the body's centre of mass, which is the balloon's centre.
    push(b, f);
  }
}

void World::ApplyAutopilots(double dt) {
  mjData* d = model_->d();
  for (auto& u : uavs_) {
    const VehicleState s = MakeState(*u);
    u->out = u->autopilot->Update(s, u->cmd, d->time, u->on_ground, dt);
    for (int k = 0; k < 3; ++k) {
      d->xfrc_applied[6 * u->body + k] += u->out.force_W[k];
      d->xfrc_applied[6 * u->body + 3 + k] += u->out.torque_W[k];
    }
    d->ctrl[u->actuator] = u->out.arm_target;
    // Take-off and landing events from the autopilot's arming.
    const bool armed = u->autopilot->armed();
    if (armed && !u->airborne_reported && s.p_W.z() + AirframeGeometry::kLegBottomZ > kTakeoffAltitude) {
      u->airborne_reported = true;
      Emit({d->time, "takeoff", u->cfg.id});
    }
    if (u->was_armed && !armed && u->on_ground && !u->crashed) {
      const Vec3 p_A = X_WA_.inverse().apply(s.p_W);
      SimEvent e(d->time, "landing", u->cfg.id);
      e.in_zone = scenario_.arena.takeoff_zone.Contains(p_A.head<2>());
      Emit(e);
      u->airborne_reported = false;
    }
    u->was_armed = armed;
  }
}

void World::Step() {
  mjModel* m = model_->m();
  mjData* d = model_->d();
  const double dt = m->opt.timestep;
  DriveTarget(dt);
  ApplyEnvironment();
  ApplyLoads();
  ApplyAutopilots(dt);
  {
    const Colliding colliding(*this);
    mj_step(m, d);
  }
  ProcessContacts();

  // The magnetic link: its translational constraint force against the release threshold.
  if (m->eq_active[magnet_eq_]) {
    double f2 = 0;
    int rows = 0;
    for (int i = 0; i < d->nefc && rows < 3; ++i)
      if (d->efc_type[i] == mjCNSTR_EQUALITY && d->efc_id[i] == magnet_eq_) {
        f2 += d->efc_force[i] * d->efc_force[i];
        ++rows;
      }
    magnet_force_ = std::sqrt(f2);
    magnet_over_steps_ = magnet_force_ > scenario_.target.ball.release_force ? magnet_over_steps_ + 1 : 0;
    if (magnet_over_steps_ >= kMagnetOverSteps) {
      m->eq_active[magnet_eq_] = 0;
      SimEvent e(d->time, "ball_released", last_basket_touch_);
      e.value = magnet_force_;
      Emit(e);
    }
  } else {
    magnet_force_ = 0;
  }
}

// The contacts of the physics step just taken: grabs, pops, collisions, landings and crashes, the
// net, the ball on the ground; then each vehicle's limit switches and gate. Reads the geom tables
// built once, and allocates nothing but the events it emits.
void World::ProcessContacts() {
  std::fill(step_switch_force_.begin(), step_switch_force_.end(), 0.0);
  std::fill(step_on_ground_.begin(), step_on_ground_.end(), false);
  const mjData* d = model_->d();
  for (int i = 0; i < d->ncon; ++i)
    if (d->contact[i].exclude == 0) OnContact(i);
  for (size_t i = 0; i < uavs_.size(); ++i) UpdateSwitches(i);
}

void World::OnContact(int i) {
  const mjModel* m = model_->m();
  mjData* d = model_->d();
  const int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
  mjtNum f6[6];
  mj_contactForce(m, d, i, f6);
  OnBallTouch(g1, g2, f6);
  OnBallTouch(g2, g1, f6);
  OnBalloonTouch(g1, g2);
  OnBalloonTouch(g2, g1);
  OnVehiclesTouch(g1, g2);
  OnWorldTouch(g1, g2);
  OnWorldTouch(g2, g1);
  // The ball on the ground: a lost ball, once.
  const bool ball_ground = (g1 == ball_geom_ && g2 == ground_geom_) || (g2 == ball_geom_ && g1 == ground_geom_);
  if (ball_ground && !ball_on_ground_) {
    ball_on_ground_ = true;
    Emit({d->time, "ball_dropped", "", ""});
  }
}

bool World::Debounce(int kind, int a, int b) {
  const double t = time();
  const auto [it, first] = last_pair_event_.try_emplace({kind, a, b}, t);
  if (first) return true;
  if (t - it->second < kContactDebounce) return false;
  it->second = t;
  return true;
}

// The ball against a vehicle: who touched it last (the link's release names them), where a
// hanging ball meets the vehicle (the basket's mouth, its rim, or the airframe: the record of how
// well the grab aligned, for the gripper's sizing), and the load on the basket's bottom.
void World::OnBallTouch(int ball, int other, const double f6[6]) {
  const int ob = geoms_[static_cast<size_t>(other)].owner;
  if (ball != ball_geom_ || ob < 0) return;
  const mjModel* m = model_->m();
  Uav& u = *uavs_[static_cast<size_t>(ob)];
  last_basket_touch_ = u.cfg.id;
  if (m->eq_active[magnet_eq_] && Debounce(kBallTouchEvent, ob, 0)) {
    const char* part = m->names + m->name_geomadr[other];
    SimEvent e(time(), "ball_contact", u.cfg.id, *part ? part : "airframe");
    e.value = std::sqrt(f6[0] * f6[0] + f6[1] * f6[1] + f6[2] * f6[2]);
    Emit(e);
  }
  if (other == u.basket_bottom) step_switch_force_[static_cast<size_t>(ob)] += std::abs(f6[0]);
}

// A vehicle's needles (or its basket) against a balloon: the balloon is popped.
void World::OnBalloonTouch(int balloon, int other) {
  const int b = geoms_[static_cast<size_t>(balloon)].balloon;
  const GeomInfo& o = geoms_[static_cast<size_t>(other)];
  if (b < 0 || o.owner < 0 || !o.popper || balloon_popped_[static_cast<size_t>(b)]) return;
  balloon_popped_[static_cast<size_t>(b)] = true;
  SimEvent e(time(), "balloon_burst", uavs_[static_cast<size_t>(o.owner)]->cfg.id);
  e.index = b;
  Emit(e);
}

// Vehicle against vehicle, the target drone included (the ball's touches are grabs, not collisions).
void World::OnVehiclesTouch(int g1, int g2) {
  const int o1 = geoms_[static_cast<size_t>(g1)].owner, o2 = geoms_[static_cast<size_t>(g2)].owner;
  if (o1 == -1 || o2 == -1 || o1 == o2 || g1 == ball_geom_ || g2 == ball_geom_) return;
  if (!Debounce(kCollisionEvent, std::min(o1, o2), std::max(o1, o2))) return;
  const auto name = [&](int o) {
    return o == kTargetOwner ? std::string("target") : uavs_[static_cast<size_t>(o)]->cfg.id;
  };
  Emit({time(), "uav_collision", name(o1 == kTargetOwner ? o2 : o1), name(o1 == kTargetOwner ? o1 : o2)});
}

// A vehicle against the world: the ground (a skid's touch, a hard landing or a crash) and the net.
void World::OnWorldTouch(int own, int other) {
  const GeomInfo& g = geoms_[static_cast<size_t>(own)];
  if (g.owner < 0) return;
  Uav& u = *uavs_[static_cast<size_t>(g.owner)];
  if (other == ground_geom_) {
    const double vz = model_->d()->qvel[u.qvel + 2];
    if (g.skid) step_on_ground_[static_cast<size_t>(g.owner)] = true;
    if (!u.crashed && (!g.skid || (!u.on_ground && vz < -kHardLandingSpeed))) {
      u.crashed = true;
      SimEvent e(time(), "crash", u.cfg.id, g.skid ? "hard_landing" : "ground");
      e.value = vz;
      Emit(e);
    }
  }
  if (geoms_[static_cast<size_t>(other)].net && Debounce(kNetEvent, g.owner, 0)) {
    const mjModel* m = model_->m();
    Emit({time(), "net_contact", u.cfg.id, m->names + m->name_geomadr[other]});
  }
}

// Vehicle i after the step's contacts: on the ground or not, its limit switches (low-passed), the
// gate they close, the grab they confirm, and lying on its side.
void World::UpdateSwitches(size_t i) {
  const double t = time();
  const double alpha = std::min(1.0, model_->m()->opt.timestep / kLimitSwitchFilter);
  Uav& u = *uavs_[i];
  u.on_ground = step_on_ground_[i];
  u.switch_force += alpha * (step_switch_force_[i] - u.switch_force);
  const bool released = !model_->m()->eq_active[magnet_eq_];
  // The switches close the basket's gate at the ball's first touch after the link let go, not
  // once it rests: a ball that bounces on the bottom while the vehicle brakes would otherwise
  // leave over the lip before it settles (ball in, bounce, out, on the ground).
  if (released && !u.gate_closed && step_switch_force_[i] >= kLimitSwitchLoad && u.basket_gate >= 0)
    u.gate_closed = true;
  if (released && u.switch_force >= kLimitSwitchLoad) {
    if (u.grab_since < 0) u.grab_since = t;
    if (!u.grab_reported && t - u.grab_since >= kGrabConfirm) {
      u.grab_reported = true;
      Emit({t, "ball_in_basket", u.cfg.id});
    }
  } else {
    u.grab_since = -1;
  }
  if (!u.crashed && u.on_ground) {
    const BodyTruth b = Body(u.body);
    if (std::acos(std::clamp(b.R_WB(2, 2), -1.0, 1.0)) > kCrashTilt) {
      u.crashed = true;
      Emit({t, "crash", u.cfg.id, "tipped_over"});
    }
  }
}

void World::UpdateTruth() {
  const mjModel* m = model_->m();
  const mjData* d = model_->d();
  truth_.t = d->time;
  truth_.target = Body(target_body_);
  const double speed = target_frozen_ ? 0.0 : target_speed_;
  truth_.target.v_W = speed * (X_WA_.R * path_.Tangent(target_s_));
  truth_.target_path_s = target_s_;
  truth_.ball = Body(ball_body_);
  truth_.ball_attached = m->eq_active[magnet_eq_] != 0;
  truth_.ball_in_basket = false;
  truth_.ball_holder.clear();
  for (const auto& u : uavs_) {
    truth_.uavs[u->cfg.id] = Body(u->body);
    if (u->grab_reported && u->switch_force >= kLimitSwitchLoad) {
      truth_.ball_in_basket = true;
      truth_.ball_holder = u->cfg.id;
    }
  }
  truth_.balloons_W.resize(balloon_geoms_.size());
  truth_.balloon_popped.resize(balloon_geoms_.size());
  for (size_t i = 0; i < balloon_geoms_.size(); ++i) {
    const int g = balloon_geoms_[i];
    truth_.balloons_W[i] = Vec3(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
    truth_.balloon_popped[i] = balloon_popped_[i];
  }
}

void World::PlaceUav(const std::string& uav, const Vec3& p_W, double yaw, bool arm_extended) {
  mjModel* m = model_->m();
  mjData* d = model_->d();
  Uav& u = Find(uav);
  const auto q = QuatToMujocoArray(Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())));
  for (int k = 0; k < 3; ++k) d->qpos[u.qpos + k] = p_W[k];
  for (int k = 0; k < 4; ++k) d->qpos[u.qpos + 3 + k] = q[static_cast<size_t>(k)];
  for (int k = 0; k < 6; ++k) d->qvel[u.qvel + k] = 0;
  const int arm_joint = m->body_jntadr[u.arm_body];
  d->qpos[m->jnt_qposadr[arm_joint]] = arm_extended ? AirframeGeometry::kArmStroke : 0.0;
  u.autopilot->ArmInAir(yaw);
  u.was_armed = true;
  u.airborne_reported = true;
  u.on_ground = false;
  VehicleCommand hold;
  hold.mode = FlightMode::kVelocity;
  hold.stamp = d->time;
  hold.extend_arm = arm_extended;
  u.cmd = hold;
  const Colliding colliding(*this);
  mj_forward(m, d);
  UpdateTruth();
}

void World::SetMassScale(const std::string& uav, double factor) {
  Uav& u = Find(uav);
  u.load_kg = (factor - 1) * model_->m()->body_mass[u.body];
  u.load_v_prev_W = Vec3(model_->d()->qvel + u.qvel);
}

// Each carried load at its vehicle's centre of mass: its weight, and the force it takes to
// accelerate it with the vehicle (the acceleration over the last step).
void World::ApplyLoads() {
  mjData* d = model_->d();
  const double dt = model_->m()->opt.timestep;
  for (auto& u : uavs_) {
    if (u->load_kg == 0) continue;
    const Vec3 v_W(d->qvel + u->qvel);
    const Vec3 a_W = (v_W - u->load_v_prev_W) / dt;
    u->load_v_prev_W = v_W;
    const Vec3 f_W = -u->load_kg * (a_W + Vec3(0, 0, kGravity));
    for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * u->body + k] += f_W[k];
  }
}

// ----- cameras -------------------------------------------------------------------------------

CameraIntrinsics World::Intrinsics(CameraKind kind) const {
  const CameraConfig& c = CameraConfigOf(scenario_, kind);
  return CameraIntrinsics::FromHorizontalFov(c.width, c.height, c.hfov);
}

Pose World::CameraPose(const std::string& uav, CameraKind kind) const {
  const Uav& u = Find(uav);
  const CameraConfig& c = CameraConfigOf(scenario_, kind);
  switch (kind) {
    case CameraKind::kHand: {
      // At the back of the end effector, looking out along the manipulator.
      const BodyTruth arm = Body(u.arm_body);
      const double back = scenario_.vehicle.arm_reach - AirframeGeometry::kArmStroke - scenario_.vehicle.gripper_radius;
      const Vec3 p = arm.p_W + arm.R_WB * Vec3(back + 0.03, 0, 0.05);
      return {arm.R_WB * R_BodyFromOptical(0, c.tilt_down), p};
    }
    case CameraKind::kGimbal: {
      // Roll and pitch stabilised; yaw follows the vehicle.
      const BodyTruth b = Body(u.body);
      const double yaw = std::atan2(b.R_WB(1, 0), b.R_WB(0, 0));
      return {RotZ(yaw) * R_BodyFromOptical(0, c.tilt_down), b.p_W + b.R_WB * Vec3(0.15, 0, -0.12)};
    }
    case CameraKind::kDown: {
      const BodyTruth b = Body(u.body);
      return {b.R_WB * R_BodyFromOptical(0, c.tilt_down), b.p_W + b.R_WB * Vec3(0, 0, -0.1)};
    }
  }
  return {};
}

// mj_ray's nearest hit, with the geoms that are gone left out: the same groups, the same
// invisible-geom rule and the same per-geom intersections as MuJoCo 2.2's mj_ray.
bool World::LineOfSightClear(const Vec3& from_W, const Vec3& to_W, const std::string& exclude_uav,
                             const std::string& target_body) const {
  const mjModel* m = model_->m();
  const mjData* d = model_->d();
  const Vec3 dir = to_W - from_W;
  const int exclude = exclude_uav.empty() ? -1 : Find(exclude_uav).body;
  double nearest = -1;
  int geom = -1;
  for (const int g : ray_geoms_) {
    if (m->geom_bodyid[g] == exclude || GeomGone(g)) continue;
    const double x = m->geom_type[g] == mjGEOM_MESH
                         ? mj_rayMesh(m, d, g, from_W.data(), dir.data())
                         : mju_rayGeom(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m->geom_size + 3 * g, from_W.data(),
                                       dir.data(), m->geom_type[g]);
    if (x >= 0 && (x < nearest || nearest < 0)) nearest = x, geom = g;
  }
  if (nearest < 0 || nearest >= 1.0 - 1e-6) return true;
  // Hitting the target itself (or its subtree) is a clear view of it.
  const int want = mj_name2id(m, mjOBJ_BODY, target_body.c_str());
  for (int b = m->geom_bodyid[geom]; b > 0; b = m->body_parentid[b])
    if (b == want) return true;
  return false;
}

}  // namespace interceptor::sim
