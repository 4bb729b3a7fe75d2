#include "sim/mjcf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/camera_model.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/units.h"

namespace interceptor::sim {

namespace {

constexpr int kStatic = 1, kUavBit = 2, kBallBit = 4, kBasketBit = 8, kBalloonBit = 16, kNeedleBit = 32;
constexpr double kNetThickness = 0.05;   // [m] half thickness of the net's contact volume
constexpr double kTetherRadius = 0.004;  // [m] drawn radius of the steel wire
constexpr double kTetherMass = 0.005;    // [kg]
constexpr double kPoleRadius = 0.03;     // [m]
constexpr double kBalloonMass = 0.02;    // [kg] skin and gas; buoyancy is applied as a force
constexpr double kZoneLine = 0.15;       // [m] width of the take-off zone's painted outline
constexpr double kArmDamping = 40;       // [N s/m] on the slide
constexpr double kArmKp = 400;           // [N/m] position servo of the slide

std::string F(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string V(const Vec3& v) { return F(v.x()) + " " + F(v.y()) + " " + F(v.z()); }
std::string Q(const Mat3& R) {
  const Quat q(R);
  return F(q.w()) + " " + F(q.x()) + " " + F(q.y()) + " " + F(q.z());
}
std::string Contact(int type, int affinity) {
  return " contype=\"" + std::to_string(type) + "\" conaffinity=\"" + std::to_string(affinity) + "\"";
}
const std::string kNoContact = Contact(0, 0);
// The tether's hook on the drone: a mocap body has no velocity for MuJoCo's constraints, so a
// soft equality's damping drags the hook 2 x time constant x speed behind the point it is tied to
// (0.28 m at 7 m/s with the default 0.02 s), and the ball swung as if on a spring-loaded, braked
// hook. The stiffest that MuJoCo takes, two physics steps (its floor on a time constant), and the
// point led ahead of the drone by that lag (World::DriveTarget) keep the hook on the drone.
double HookTimeConstant(const MjcfOptions& o) { return 2 * o.timestep; }
// The basket's contacts: stiff, at MuJoCo's floor of two steps (or 5 ms, should the step be finer).
double NetTimeConstant(const MjcfOptions& o) { return std::max(0.005, 2 * o.timestep); }

// The airframe: its body and free joint, frame, rotors and skids.
void Airframe(std::ostringstream& x, const Scenario& s, const UavConfig& u, const Pose& X_WA) {
  using G = AirframeGeometry;
  const Vec3 p_W = X_WA.apply(Vec3(u.start.x(), u.start.y(), -G::kLegBottomZ + 0.001));
  const Mat3 R_WB = X_WA.R;  // start facing along the arena's length
  const std::string id = u.id;
  const std::string uav = Contact(kUavBit, kStatic | kUavBit | kBallBit);
  const bool grabber = u.role == UavRole::kGrabber;
  const std::string colour = grabber ? "0.15 0.35 0.8 1" : "0.8 0.35 0.1 1";
  x << "    <body name=\"" << names::Uav(id) << "\" pos=\"" << V(p_W) << "\" quat=\"" << Q(R_WB) << "\">\n"
    << "      <freejoint name=\"" << names::UavFree(id) << "\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << F(s.vehicle.mass) << "\" diaginertia=\"0.6 0.6 1.0\"/>\n"
    << "      <geom name=\"uav/" << id << "/frame\" type=\"box\" size=\"" << G::kFrameHalf << " " << G::kFrameHalf
    << " 0.06\" rgba=\"" << colour << "\"" << uav << "/>\n";
  for (int i = 0; i < 4; ++i) {
    const double sx = (i & 1) ? 1 : -1, sy = (i & 2) ? 1 : -1;
    x << "      <geom name=\"uav/" << id << "/rotor" << i << "\" type=\"cylinder\" size=\"" << G::kRotorRadius
      << " 0.01\" pos=\"" << F(sx * G::kRotorOffset) << " " << F(sy * G::kRotorOffset)
      << " 0.07\" rgba=\"0.2 0.2 0.2 0.6\"" << uav << "/>\n"
      << "      <geom type=\"capsule\" fromto=\"0 0 0.04 " << F(sx * G::kRotorOffset) << " " << F(sy * G::kRotorOffset)
      << " 0.06\" size=\"0.02\" rgba=\"0.1 0.1 0.1 1\"" << kNoContact << "/>\n";
  }
  for (int side = -1; side <= 1; side += 2) {
    x << "      <geom name=\"uav/" << id << "/skid" << (side < 0 ? 0 : 1)
      << "\" type=\"box\" size=\"0.3 0.02 0.01\" pos=\"0 " << F(side * 0.25) << " " << F(G::kLegBottomZ + 0.01)
      << "\" rgba=\"0.1 0.1 0.1 1\"" << uav << "/>\n"
      << "      <geom type=\"capsule\" fromto=\"0 " << F(side * 0.22) << " -0.05 0 " << F(side * 0.25) << " "
      << F(G::kLegBottomZ + 0.02) << "\" size=\"0.012\" rgba=\"0.1 0.1 0.1 1\"" << kNoContact << "/>\n";
  }
}

// The manipulator: a boom on a slide; its end effector is 0.3 m out when retracted (inside the
// 1.2 m footprint) and arm_reach out when extended.
void Arm(std::ostringstream& x, const Scenario& s, const std::string& id) {
  using G = AirframeGeometry;
  const double ee_retracted = s.vehicle.arm_reach - G::kArmStroke;
  x << "      <body name=\"" << names::UavArm(id) << "\" pos=\"0 0 " << F(s.vehicle.arm_height) << "\">\n"
    << "        <inertial pos=\"" << F(ee_retracted) << " 0 0\" mass=\"0.3\" diaginertia=\"0.005 0.005 0.005\"/>\n"
    << "        <joint name=\"" << names::UavArmJoint(id) << "\" type=\"slide\" axis=\"1 0 0\" range=\"0 "
    << G::kArmStroke << "\" damping=\"" << kArmDamping << "\"/>\n"
    << "        <geom type=\"capsule\" fromto=\"0 0 0 " << F(ee_retracted - s.vehicle.gripper_radius)
    << " 0 0\" size=\"0.015\" "
    << "rgba=\"0.6 0.6 0.6 1\" group=\"2\"" << kNoContact << "/>\n";
}

// The end effector: a grabber's basket with its gate, or a popper's needles.
void EndEffector(std::ostringstream& x, const Scenario& s, const UavConfig& u, const MjcfOptions& o) {
  using G = AirframeGeometry;
  const std::string id = u.id;
  const bool grabber = u.role == UavRole::kGrabber;
  const double ee_retracted = s.vehicle.arm_reach - G::kArmStroke;
  if (grabber) {
    // A basket open at the front (+x, where the ball comes from); its net closes the back part of
    // the top as a lid and leaves a slot at the front for the tether. The ball stops at the back
    // wall; pressed on, it cannot ride up over the wall, so the tether's tension rises until the
    // magnetic link lets go, and the ball comes to rest on the bottom's limit switches.
    const double c = ee_retracted, r = s.vehicle.gripper_radius, t = 0.012;
    // The net stops the ball: MuJoCo's default contact (time constant 0.02 s) lets a 60 g ball
    // met head-on at 9 m/s sink 6.6 cm into a surface, past the middle of a 2.4 cm wall and out
    // through it (seen in head-on engagements: the ball came out behind the basket). A stiff,
    // critically damped contact that wins over the ball's own (priority) sank it 1.7 cm at a 5 ms
    // time constant and returns it without a bounce, as a net does; at the 4 ms physics step the
    // time constant is MuJoCo's floor of two steps, 8 ms (NetTimeConstant).
    const std::string stiff = " priority=\"1\" solref=\"" + F(NetTimeConstant(o)) + " 1\"";
    const std::string b = Contact(kBasketBit, kBallBit | kBalloonBit) + stiff + " group=\"2\"";
    x << "        <geom name=\"uav/" << id << "/basket_back\" type=\"box\" size=\"" << t << " " << r << " " << r
      << "\" pos=\"" << F(c - r) << " 0 0\" rgba=\"0.9 0.9 0.9 0.5\"" << b << "/>\n"
      << "        <geom name=\"" << names::BasketBottom(id) << "\" type=\"box\" size=\"" << r << " " << r << " " << t
      << "\" pos=\"" << F(c) << " 0 " << F(-r) << "\" rgba=\"0.9 0.9 0.9 0.5\"" << b << "/>\n"
      << "        <geom name=\"uav/" << id << "/basket_lid\" type=\"box\" size=\"" << F(0.6 * r) << " " << r << " " << t
      << "\" pos=\"" << F(c - 0.4 * r) << " 0 " << F(r) << "\" rgba=\"0.9 0.9 0.9 0.5\"" << b
      << "/>\n"
      // A low lip at the front keeps a caught ball from rolling out when the vehicle brakes.
      << "        <geom name=\"uav/" << id << "/basket_lip\" type=\"box\" size=\"" << t << " " << r << " " << F(0.2 * r)
      << "\" pos=\"" << F(c + r) << " 0 " << F(-0.8 * r) << "\" rgba=\"0.9 0.9 0.9 0.5\"" << b
      << "/>\n"
      // The gate: a flap over the front above the lip that a servo closes once the bottom's limit
      // switches hold the ball, so that the ball stays in whatever the vehicle does on the way
      // home. Until then it is gone (World::GeomGone): no contacts, not rendered.
      << "        <geom name=\"" << names::BasketGate(id) << "\" type=\"box\" size=\"" << t << " " << r << " "
      << F(0.8 * r) << "\" pos=\"" << F(c + r) << " 0 " << F(0.2 * r) << "\" rgba=\"0.9 0.9 0.9 0.5\"" << b
      << "/>\n"
      // ... and with it a flap over the tether's slot in the lid, out of which a ball bouncing in
      // the wide basket could leave when the vehicle turns for home.
      << "        <geom name=\"" << names::BasketSlotGate(id) << "\" type=\"box\" size=\"" << F(0.4 * r) << " " << r
      << " " << t << "\" pos=\"" << F(c + 0.6 * r) << " 0 " << F(r) << "\" rgba=\"0.9 0.9 0.9 0.5\"" << b << "/>\n";
    for (int side = -1; side <= 1; side += 2)
      x << "        <geom name=\"uav/" << id << "/basket_side" << (side < 0 ? 0 : 1) << "\" type=\"box\" size=\"" << r
        << " " << t << " " << r << "\" pos=\"" << F(c) << " " << F(side * r) << " 0\" rgba=\"0.9 0.9 0.9 0.5\"" << b
        << "/>\n";
  } else {
    const double c = ee_retracted;
    x << "        <geom name=\"" << names::Needles(id) << "\" type=\"sphere\" size=\"" << G::kNeedleRadius
      << "\" pos=\"" << F(c) << " 0 0\" rgba=\"0.8 0.8 0.8 0.08\" group=\"2\"" << Contact(kNeedleBit, kBalloonBit)
      << "/>\n";
    for (int i = 0; i < 6; ++i) {
      const double a = i * std::numbers::pi / 3;
      x << "        <geom type=\"capsule\" fromto=\"" << F(c - 0.08) << " 0 0 " << F(c + 0.1) << " "
        << F(0.07 * std::cos(a)) << " " << F(0.07 * std::sin(a)) << "\" size=\"0.003\" rgba=\"0.7 0.7 0.7 1\""
        << kNoContact << "/>\n";
    }
  }
}

void Interceptor(std::ostringstream& x, const Scenario& s, const UavConfig& u, const Pose& X_WA, const MjcfOptions& o) {
  Airframe(x, s, u, X_WA);
  Arm(x, s, u.id);
  EndEffector(x, s, u, o);
  x << "      </body>\n    </body>\n";
}

// The model's options, visuals and assets; the world body's light and ground.
void Preamble(std::ostringstream& x, const Scenario& s, const MjcfOptions& o) {
  const Vec3& size = s.arena.size;
  x << "<mujoco model=\"" << s.name << "\">\n"
    << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
    // Sparse constraint Jacobians: the same solution to rounding (seed 4's events agree to 1e-8)
    // for 85 % of the dense ones' CPU time in this scene of 48 dofs, most of them far apart.
    << "  <option timestep=\"" << F(o.timestep) << "\" gravity=\"0 0 " << F(-kGravity) << "\" jacobian=\"sparse\"/>\n"
    << "  <size njmax=\"400\" nconmax=\"100\"/>\n"
    << "  <visual>\n"
    << "    <global offwidth=\"" << o.offscreen_width << "\" offheight=\"" << o.offscreen_height
    << "\"/>\n"
    // Coarser built-in meshes than MuJoCo's 28 x 16 (a 16-gon ball is round to the detector's
    // circularity): on a software renderer the vertices are the CPU's work, a fifth of a frame.
    << "    <quality shadowsize=\"0\" offsamples=\"0\" numslices=\"16\" numstacks=\"8\" numquads=\"1\"/>\n"
    << "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.4 0.4 0.4\" specular=\"0 0 0\"/>\n"

    << "  </visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.7 0.9\" rgb2=\"0.85 0.9 0.97\" "
       "width=\"256\" height=\"256\"/>\n"
    << "    <texture name=\"sand\" type=\"2d\" builtin=\"checker\" rgb1=\"0.62 0.55 0.42\" rgb2=\"0.58 0.51 0.38\" "
       "width=\"256\" height=\"256\" mark=\"random\" random=\"0.08\" markrgb=\"0.5 0.45 0.33\"/>\n"
    << "    <material name=\"sand\" texture=\"sand\" texrepeat=\"" << F(size.x() / 2) << " " << F(size.y() / 2)
    << "\" specular=\"0\"/>\n"
    << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light name=\"sun\" directional=\"true\" pos=\"0 0 60\" dir=\"0.3 0.2 -1\" diffuse=\"0.6 0.6 0.6\" "
       "specular=\"0 0 0\" castshadow=\"false\"/>\n"
    // A plane's third size is its grid for rendering, drawn quad by quad: at 0.1 m MuJoCo drew as
    // many as it may (mjMAXPLANEGRID lines each way), 3 ms of every frame's CPU on llvmpipe; under
    // a directional sun without specular light the grid changes no pixel.
    << "    <geom name=\"" << names::kGround << "\" type=\"plane\" size=\"" << F(size.x()) << " " << F(size.x())
    << " 5\" material=\"sand\"" << Contact(kStatic, kUavBit | kBallBit) << "/>\n";
}

void Arena(std::ostringstream& x, const Scenario& s, const MjcfOptions& o, const Pose& X_WA) {
  const Vec3& size = s.arena.size;
  // The arena: net walls and ceiling (contact volumes), and the painted take-off zone.
  const std::string net_rgba = o.render_net ? "0.3 0.3 0.3 0.12" : "0 0 0 0";
  const std::string net = Contact(kStatic, kUavBit | kBallBit) + " group=\"3\"";
  const double hx = size.x() / 2, hy = size.y() / 2, h = size.z();
  x << "    <body name=\"" << names::kArena << "\" quat=\"" << Q(X_WA.R) << "\">\n";
  x << "      <geom name=\"net/north\" type=\"box\" size=\"" << F(hx) << " " << kNetThickness << " " << F(h / 2)
    << "\" pos=\"0 " << F(hy + kNetThickness) << " " << F(h / 2) << "\" rgba=\"" << net_rgba << "\"" << net << "/>\n";
  x << "      <geom name=\"net/south\" type=\"box\" size=\"" << F(hx) << " " << kNetThickness << " " << F(h / 2)
    << "\" pos=\"0 " << F(-hy - kNetThickness) << " " << F(h / 2) << "\" rgba=\"" << net_rgba << "\"" << net << "/>\n";
  x << "      <geom name=\"net/east\" type=\"box\" size=\"" << kNetThickness << " " << F(hy) << " " << F(h / 2)
    << "\" pos=\"" << F(hx + kNetThickness) << " 0 " << F(h / 2) << "\" rgba=\"" << net_rgba << "\"" << net << "/>\n";
  x << "      <geom name=\"net/west\" type=\"box\" size=\"" << kNetThickness << " " << F(hy) << " " << F(h / 2)
    << "\" pos=\"" << F(-hx - kNetThickness) << " 0 " << F(h / 2) << "\" rgba=\"" << net_rgba << "\"" << net << "/>\n";
  x << "      <geom name=\"net/ceiling\" type=\"box\" size=\"" << F(hx) << " " << F(hy) << " " << kNetThickness
    << "\" pos=\"0 0 " << F(h + kNetThickness) << "\" rgba=\"0 0 0 0\"" << net << "/>\n";
  // The zone's lines in a body of their own: with no geom that collides, MuJoCo's broad phase
  // leaves it out, where in the arena's body each line was a geom pair with every vehicle's geom
  // at every step. The geoms keep their order, hence their ids.
  x << "    </body>\n";
  x << "    <body name=\"" << names::kZone << "\" quat=\"" << Q(X_WA.R) << "\">\n";
  const Vec2 zc = s.arena.takeoff_zone.center, zh = s.arena.takeoff_zone.size / 2;
  const double lw = kZoneLine / 2;
  for (int side = -1; side <= 1; side += 2) {
    x << "      <geom name=\"zone/x" << (side < 0 ? 0 : 1) << "\" type=\"box\" size=\"" << F(zh.x()) << " " << F(lw)
      << " 0.002\" pos=\"" << F(zc.x()) << " " << F(zc.y() + side * (zh.y() - lw)) << " 0.002\" rgba=\"1 1 1 1\""
      << kNoContact << "/>\n";
    x << "      <geom name=\"zone/y" << (side < 0 ? 0 : 1) << "\" type=\"box\" size=\"" << F(lw) << " " << F(zh.y())
      << " 0.002\" pos=\"" << F(zc.x() + side * (zh.x() - lw)) << " " << F(zc.y()) << " 0.002\" rgba=\"1 1 1 1\""
      << kNoContact << "/>\n";
  }
  x << "    </body>\n";
}

void Balloons(std::ostringstream& x, const Scenario& s, const Pose& X_WA) {
  // Balloons on poles: a ball joint at the pole's top lets each sway.
  for (size_t i = 0; i < s.balloons.positions.size(); ++i) {
    const Vec2& q = s.balloons.positions[i];
    const Vec3 base = X_WA.apply(Vec3(q.x(), q.y(), 0));
    const double r = s.balloons.diameter / 2;
    x << "    <body name=\"pole/" << i << "\" pos=\"" << V(base) << "\">\n"
      << "      <geom type=\"cylinder\" fromto=\"0 0 0 0 0 " << F(s.balloons.pole_height) << "\" size=\"" << kPoleRadius
      << "\" rgba=\"0.85 0.85 0.85 1\"" << kNoContact << "/>\n"
      << "      <body name=\"" << names::Balloon(static_cast<int>(i)) << "\" pos=\"0 0 " << F(s.balloons.pole_height)
      << "\">\n"
      << "        <joint name=\"balloon/" << i << "/sway\" type=\"ball\" damping=\"0.02\" stiffness=\"0.5\"/>\n"
      << "        <geom name=\"" << names::BalloonGeom(static_cast<int>(i)) << "\" type=\"sphere\" size=\"" << F(r)
      << "\" pos=\"0 0 " << F(r + 0.02) << "\" mass=\"" << kBalloonMass << "\" rgba=\"0.1 0.75 0.15 1\""
      << Contact(kBalloonBit, kNeedleBit | kBasketBit) << "/>\n"
      << "      </body>\n    </body>\n";
  }
}

void Distractors(std::ostringstream& x, const Scenario& s, const Pose& X_WA) {
  const double hx = s.arena.size.x() / 2, hy = s.arena.size.y() / 2;
  const Vec2 zc = s.arena.takeoff_zone.center, zh = s.arena.takeoff_zone.size / 2;
  // Distractors on request: yellow (ball-coloured) and green (balloon-coloured) objects lying on
  // the ground, outside the take-off zone, drawn from the seed. They do not collide.
  if (s.cameras.stress.distractors > 0) {
    Rng rng = Rng(s.seed).Fork("distractors");
    for (int i = 0; i < s.cameras.stress.distractors; ++i) {
      const bool yellow = i % 2 == 0;
      const double r = yellow ? rng.Uniform(0.04, 0.12) : rng.Uniform(0.15, 0.35);
      Vec2 q;
      do q = Vec2(rng.Uniform(-hx + 2, hx - 2), rng.Uniform(-hy + 2, hy - 2));
      while (std::abs(q.x() - zc.x()) < zh.x() + 1 && std::abs(q.y() - zc.y()) < zh.y() + 1);
      x << "    <geom name=\"distractor/" << i << "\" type=\"sphere\" size=\"" << F(r) << "\" pos=\""
        << V(X_WA.apply(Vec3(q.x(), q.y(), r))) << "\" rgba=\"" << (yellow ? "1 0.85 0 1" : "0.1 0.75 0.15 1") << "\""
        << kNoContact << "/>\n";
    }
  }
}

void Target(std::ostringstream& x, const Scenario& s, const Pose& X_WA) {
  // The target drone (kinematic: driven along its path), its tether and the ball.
  const FigureEightPath path(s.target.path);
  const Vec3 p0 = X_WA.apply(path.Position(0));
  const double L = s.target.ball.tether, rb = s.target.ball.diameter / 2;
  const std::string dark = "0.08 0.08 0.08 1";
  const std::string tgt = Contact(kUavBit, kUavBit | kBallBit);
  x << "    <body name=\"" << names::kTarget << "\" mocap=\"true\" pos=\"" << V(p0) << "\">\n"
    << "      <geom name=\"target/frame\" type=\"box\" size=\"0.1 0.1 0.04\" rgba=\"" << dark << "\"" << tgt << "/>\n";
  for (int i = 0; i < 4; ++i) {
    const double a = std::numbers::pi / 4 + i * std::numbers::pi / 2, d = 0.17;
    x << "      <geom type=\"capsule\" fromto=\"0 0 0 " << F(d * std::cos(a)) << " " << F(d * std::sin(a))
      << " 0.02\" size=\"0.015\" rgba=\"" << dark << "\"" << kNoContact << "/>\n"
      << "      <geom name=\"target/rotor" << i << "\" type=\"cylinder\" size=\"0.08 0.01\" pos=\""
      << F(d * std::cos(a)) << " " << F(d * std::sin(a)) << " 0.03\" rgba=\"0.15 0.15 0.15 1\"" << tgt << "/>\n";
  }
  x << "    </body>\n";
  // The point the tether's hook is tied to: a mocap body of its own that the world leads ahead of
  // the drone by the hook's lag (World::DriveTarget), so that the hook itself rides on the drone.
  x << "    <body name=\"" << names::kHookPoint << "\" mocap=\"true\" pos=\"" << V(p0) << "\"/>\n";
  x << "    <body name=\"" << names::kTether << "\" pos=\"" << V(p0) << "\">\n"
    << "      <freejoint/>\n"
    << "      <geom type=\"capsule\" fromto=\"0 0 0 0 0 " << F(-L) << "\" size=\"" << kTetherRadius << "\" mass=\""
    << kTetherMass << "\" rgba=\"0.55 0.55 0.6 1\" group=\"3\"" << kNoContact << "/>\n"
    << "    </body>\n";
  x << "    <body name=\"" << names::kBall << "\" pos=\"" << V(p0 - Vec3(0, 0, L + rb)) << "\">\n"
    << "      <freejoint/>\n"
    << "      <geom name=\"" << names::kBallGeom << "\" type=\"sphere\" size=\"" << F(rb) << "\" mass=\""
    << F(s.target.ball.mass) << "\" rgba=\"1 0.85 0 1\" friction=\"1 0.05 0.01\""
    << Contact(kBallBit, kStatic | kUavBit | kBasketBit) << "/>\n"
    << "    </body>\n";
}

void Cameras(std::ostringstream& x, const Scenario& s) {
  // Camera placeholders: their poses are written each frame from the vehicle state and mounts.
  for (const UavConfig& u : s.uavs) {
    const auto cam = [&](const char* kind, const CameraConfig& c) {
      const CameraIntrinsics K = CameraIntrinsics::FromHorizontalFov(c.width, c.height, c.hfov);
      x << "    <camera name=\"" << names::Camera(u.id, kind) << "\" mode=\"fixed\" fovy=\""
        << F(RadToDeg(K.VerticalFov())) << "\"/>\n";
    };
    cam("hand", s.cameras.hand);
    cam("gimbal", s.cameras.gimbal);
    cam("down", s.cameras.down);
  }
}

// Body pairs MuJoCo's broad phase would hand to the narrow phase, geom pair by geom pair, though
// the built-in filter refuses every one of them: a vehicle and its own arm (parent and child, 13
// by 9 geoms at every step) and the static bodies among themselves (one weld). Excluded, they are
// dropped before their geoms are visited; the contacts are the same, in the same order
// (World.ExcludedBodyPairsAreOnesTheFilterRefuses).
void ExcludedPairs(std::ostringstream& x, const Scenario& s) {
  x << "  <contact>\n";
  const auto exclude = [&](const std::string& a, const std::string& b) {
    x << "    <exclude body1=\"" << a << "\" body2=\"" << b << "\"/>\n";
  };
  exclude("world", names::kArena);
  exclude("world", names::kTarget);
  exclude(names::kArena, names::kTarget);
  for (const UavConfig& u : s.uavs) exclude(names::Uav(u.id), names::UavArm(u.id));
  x << "  </contact>\n";
}

// The tether's hook and the magnetic link; each manipulator's slide servo.
void EqualitiesAndActuators(std::ostringstream& x, const Scenario& s, const MjcfOptions& o) {
  x << "  <equality>\n"
    << "    <connect name=\"" << names::kHook << "\" body1=\"" << names::kTether << "\" body2=\"" << names::kHookPoint
    << "\" anchor=\"0 0 0\" solref=\"" << F(HookTimeConstant(o)) << " 1\"/>\n"
    << "    <weld name=\"" << names::kMagnet << "\" body1=\"" << names::kBall << "\" body2=\"" << names::kTether
    << "\"/>\n"
    << "  </equality>\n";
  x << "  <actuator>\n";
  for (const UavConfig& u : s.uavs)
    x << "    <position name=\"" << names::UavArmActuator(u.id) << "\" joint=\"" << names::UavArmJoint(u.id)
      << "\" kp=\"" << kArmKp << "\" ctrlrange=\"0 " << AirframeGeometry::kArmStroke << "\"/>\n";
  x << "  </actuator>\n</mujoco>\n";
}

}  // namespace

std::string BuildMjcf(const Scenario& s, const MjcfOptions& o) {
  // The grabber lands on its skids, not on its basket; and the retracted basket stays ahead of the
  // frame, where the hand camera behind it sees out.
  if (s.vehicle.arm_height - s.vehicle.gripper_radius < AirframeGeometry::kLegBottomZ + 0.01)
    throw InputError("vehicle: the basket reaches below the skids (arm_height_m - gripper_radius_m < " +
                     std::to_string(AirframeGeometry::kLegBottomZ + 0.01) + " m)");
  if (s.vehicle.arm_reach - AirframeGeometry::kArmStroke - s.vehicle.gripper_radius < 0.05)
    throw InputError("vehicle: arm_reach_m - 0.3 m of stroke leaves no room behind the basket (gripper_radius_m)");
  const Pose X_WA = s.arena.X_WA();
  std::ostringstream x;
  Preamble(x, s, o);
  Arena(x, s, o, X_WA);
  Balloons(x, s, X_WA);
  Distractors(x, s, X_WA);
  Target(x, s, X_WA);
  for (const UavConfig& u : s.uavs) Interceptor(x, s, u, X_WA, o);
  Cameras(x, s);
  x << "  </worldbody>\n";
  ExcludedPairs(x, s);
  EqualitiesAndActuators(x, s, o);
  return x.str();
}

}  // namespace interceptor::sim
