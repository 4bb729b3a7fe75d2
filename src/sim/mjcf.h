// The scenario as a MuJoCo world (MJCF). `interceptor sim --export-mjcf FILE` writes this text,
// so that a user can open the world in MuJoCo's own viewer.
//
// Frames: MJCF's world frame is W (ENU, origin on the ground at the arena centre). The arena's
// geoms sit in a static body rotated by the arena yaw.
//
// Collision classes (contype = own bit, conaffinity = the bits it touches):
//   static (ground, net)  1 | uav (frames, rotors, the target drone)  2 | ball  4 | basket  8
//   balloon 16 | needles 32. The tether, poles and markings touch nothing. A grabber's basket
//   pops balloons too (a hybrid end effector).
#pragma once

#include <string>

#include "core/scenario.h"

namespace interceptor::sim {

// Names of bodies, geoms, joints and cameras, in one place for the generator and the world.
namespace names {
inline std::string Uav(const std::string& id) { return "uav/" + id; }
inline std::string UavArm(const std::string& id) { return "uav/" + id + "/arm"; }
inline std::string UavFree(const std::string& id) { return "uav/" + id + "/free"; }
inline std::string UavArmJoint(const std::string& id) { return "uav/" + id + "/arm_slide"; }
inline std::string UavArmActuator(const std::string& id) { return "uav/" + id + "/arm_motor"; }
inline std::string BasketBottom(const std::string& id) { return "uav/" + id + "/basket_bottom"; }
inline std::string BasketGate(const std::string& id) { return "uav/" + id + "/basket_gate"; }
inline std::string BasketSlotGate(const std::string& id) { return "uav/" + id + "/basket_slot_gate"; }
inline std::string Needles(const std::string& id) { return "uav/" + id + "/needles"; }
inline std::string Camera(const std::string& id, const std::string& kind) { return "cam/" + id + "/" + kind; }
inline std::string Balloon(int i) { return "balloon/" + std::to_string(i); }
inline std::string BalloonGeom(int i) { return "balloon/" + std::to_string(i) + "/skin"; }
inline const char* kTarget = "target";
inline const char* kTether = "tether";
inline const char* kBall = "ball";
inline const char* kBallGeom = "ball/skin";
inline const char* kHook = "hook";
inline const char* kHookPoint = "target/hook_point";  // the mocap body the hook is tied to
inline const char* kMagnet = "magnet";
inline const char* kGround = "ground";
inline const char* kArena = "arena";  // the nets
inline const char* kZone = "zone";    // the take-off zone's painted lines
}  // namespace names

// Geometry of the interceptor airframe that the world and the tests need [m], in B.
struct AirframeGeometry {
  static constexpr double kArmStroke = 0.3;     // slide travel of the manipulator
  static constexpr double kNeedleRadius = 0.1;  // effective radius of the popper's needles
  static constexpr double kLegBottomZ = -0.26;  // skids below the CoM
  static constexpr double kFrameHalf = 0.25;    // half side of the central frame box
  static constexpr double kRotorOffset = 0.38;  // rotor centres at (+-, +-)
  static constexpr double kRotorRadius = 0.19;
};

struct MjcfOptions {
  double timestep = 0.004;     // [s] physics step (250 Hz)
  bool render_net = true;      // draw the net walls (they always collide)
  int offscreen_width = 1280;  // [px] largest camera image
  int offscreen_height = 720;
};

std::string BuildMjcf(const Scenario& scenario, const MjcfOptions& options = {});

}  // namespace interceptor::sim
