#include "guidance/collision_cone.h"

#include <cmath>
#include <limits>

namespace interceptor {

namespace {
constexpr double kTiny = 1e-12;
}

LosVelocity DecomposeLosVelocity(const Vec3& p_rel, const Vec3& v_rel) {
  LosVelocity out;
  out.range = p_rel.norm();
  if (out.range < kTiny) {
    out.v_r = -v_rel.norm();
    return out;
  }
  const Vec3 e_r = p_rel / out.range;
  // Azimuth direction: horizontal and normal to the LOS; for a vertical LOS any horizontal axis.
  Vec3 e_theta = Vec3::UnitZ().cross(e_r);
  if (e_theta.norm() < kTiny) e_theta = Vec3::UnitY();
  e_theta.normalize();
  const Vec3 e_phi = e_r.cross(e_theta);
  out.v_r = v_rel.dot(e_r);
  out.v_theta = v_rel.dot(e_theta);
  out.v_phi = v_rel.dot(e_phi) + 0.0;  // + 0.0 turns a -0 into 0 for printing
  return out;
}

bool InCollisionCone(const LosVelocity& los, double safe_radius) {
  if (!(los.v_r < 0)) return false;
  const double perp2 = los.v_theta * los.v_theta + los.v_phi * los.v_phi;
  return los.range * los.range * perp2 <= safe_radius * safe_radius * (perp2 + los.v_r * los.v_r);
}

double MinimumEquivalentRadius(const LosVelocity& los) {
  if (!(los.v_r < 0)) return std::numeric_limits<double>::infinity();
  const double perp2 = los.v_theta * los.v_theta + los.v_phi * los.v_phi;
  return los.range * std::sqrt(perp2 / (perp2 + los.v_r * los.v_r));
}

double TimeToClosestApproach(const Vec3& p_rel, const Vec3& v_rel) {
  const double v2 = v_rel.squaredNorm();
  if (v2 < kTiny) return 0;
  const double t = -p_rel.dot(v_rel) / v2;
  return t > 0 ? t : 0;
}

}  // namespace interceptor
