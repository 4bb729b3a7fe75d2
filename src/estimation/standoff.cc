#include "estimation/standoff.h"

#include <algorithm>
#include <cmath>

namespace interceptor {

double PathCurvature(const FigureEightPath& path, double s, double ds) {
  const Vec3 a = path.Tangent(s - ds), b = path.Tangent(s + ds);
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) / (2 * ds);
}

namespace {

constexpr double kStep = 1.0;  // [m] of arc between the checks below

// The stretch the target flies before it reaches s is straight.
bool StraightRunIn(const FigureEightPath& path, double s, double dir, const StandoffParams& prm) {
  for (double back = kStep; back <= prm.run_in; back += kStep)
    if (PathCurvature(path, s - dir * back) > prm.max_curvature) return false;
  return true;
}

// No other leg of the path passes within the clearance of the point at s.
bool ClearOfOtherLegs(const FigureEightPath& path, double s, const StandoffParams& prm) {
  const Vec3 p = path.Position(s);
  const double lap = path.length();
  for (double ds = prm.clearance_arc; ds <= lap - prm.clearance_arc; ds += kStep)
    if ((path.Position(s + ds) - p).norm() < prm.clearance) return false;
  return true;
}

}  // namespace

std::vector<StandoffPoint> PlanStandoffs(const FigureEightPath& path, double s_target, double v_target,
                                         const Vec3& p_int, const StandoffParams& prm, double direction) {
  const double dir = direction >= 0 ? 1.0 : -1.0;
  std::vector<StandoffPoint> out;
  const double lap = path.length();
  if (!(v_target > 0.05) || !(lap > 0)) return out;
  for (int i = 0; i < prm.samples; ++i) {
    StandoffPoint c;
    c.s = lap * i / prm.samples;
    c.curvature = PathCurvature(path, c.s);
    if (c.curvature > prm.max_curvature) continue;
    if (!StraightRunIn(path, c.s, dir, prm) || !ClearOfOtherLegs(path, c.s, prm)) continue;
    double ahead = std::fmod(dir * (c.s - s_target), lap);
    if (ahead < 0) ahead += lap;
    c.time_to_go = ahead / v_target;
    c.p_W = path.Position(c.s) - Vec3(0, 0, prm.ball_drop);
    Vec3 t = dir * path.Tangent(c.s);
    t.z() = 0;
    c.facing_W = t.norm() > 1e-6 ? Vec3(-t.normalized()) : Vec3::UnitX();
    c.feasible = (c.p_W - p_int).norm() / prm.interceptor_speed + prm.settle_time < c.time_to_go;
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const StandoffPoint& a, const StandoffPoint& b) {
    if (a.feasible != b.feasible) return a.feasible;
    return a.time_to_go < b.time_to_go;
  });
  return out;
}

bool StandoffSelector::Update(double t, const FigureEightPath& path, const PathMotion& ball, const Vec3& p_W,
                              const StandoffParams& params) {
  if (has_point_ && last_plan_ && t - *last_plan_ <= replan_every_s_) return false;
  last_plan_ = t;
  const std::vector<StandoffPoint> pts = PlanStandoffs(path, ball.s, ball.speed, p_W, params, ball.dir);
  if (has_point_)
    for (const StandoffPoint& p : pts)
      if (std::abs(p.s - point_.s) < 1e-6) {
        point_ = p;
        return false;
      }
  if (pts.empty() || !pts.front().feasible) return false;
  point_ = pts.front();
  has_point_ = true;
  return true;
}

}  // namespace interceptor
