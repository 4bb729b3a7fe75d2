#include "guidance/gripper_design.h"

#include <algorithm>
#include <cmath>

namespace interceptor {

const char* ToString(Engagement e) {
  switch (e) {
    case Engagement::kHeadOn: return "head-on";
    case Engagement::kTailChase: return "tail-chase";
    case Engagement::kStationary: return "stationary";
  }
  return "?";
}

bool ParseEngagement(const std::string& text, Engagement& e) {
  if (text == "head-on")
    e = Engagement::kHeadOn;
  else if (text == "tail-chase")
    e = Engagement::kTailChase;
  else if (text == "stationary")
    e = Engagement::kStationary;
  else
    return false;
  return true;
}

GripperDesign DesignGripper(const GripperDesignInput& in) {
  GripperDesign out;
  const bool finite = std::isfinite(in.target_speed) && std::isfinite(in.interceptor_speed) &&
                      std::isfinite(in.misalignment) && std::isfinite(in.range) && std::isfinite(in.target_radius);
  if (!finite || in.target_speed < 0 || in.interceptor_speed < 0 || !(in.range > 0)) {
    out.status = GripperDesign::Status::kInvalidInput;
    out.reason = "speeds must be >= 0 and the range > 0, all finite";
    return out;
  }
  out.balloon = in.engagement == Engagement::kStationary;
  out.target_radius =
      in.target_radius >= 0 ? in.target_radius : (out.balloon ? kBalloonRadiusTable1 : kBallRadiusTable1);

  const double c = std::cos(in.misalignment), s = std::sin(in.misalignment);
  const Vec3 p_rel(in.range, 0, 0);  // target ahead along the LOS
  Vec3 v_t = Vec3::Zero(), v_m(in.interceptor_speed, 0, 0);
  switch (in.engagement) {
    case Engagement::kHeadOn: v_t = -in.target_speed * Vec3(c, s, 0); break;
    case Engagement::kTailChase: v_t = in.target_speed * Vec3(c, s, 0); break;
    case Engagement::kStationary: v_m = in.interceptor_speed * Vec3(c, s, 0); break;
  }
  out.los = DecomposeLosVelocity(p_rel, v_t - v_m);
  out.r_eq = MinimumEquivalentRadius(out.los);
  if (!std::isfinite(out.r_eq)) {
    out.status = GripperDesign::Status::kNotClosing;
    out.reason = "the interceptor does not close on the target (V_r >= 0): no gripper is large enough";
    return out;
  }
  out.gripper_radius = out.balloon ? std::max(0.0, out.r_eq - out.target_radius) : out.r_eq + out.target_radius;
  return out;
}

}  // namespace interceptor
