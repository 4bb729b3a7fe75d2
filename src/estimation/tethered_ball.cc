#include "estimation/tethered_ball.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "core/units.h"

namespace interceptor {

BallState PredictTetheredBall(const BallState& now, double t0, double t1, const std::function<Vec3(double)>& anchor_W,
                              const TetheredBallParams& prm) {
  BallState x = now;
  const Vec3 g(0, 0, -kGravity);
  const double step = std::max(1e-4, prm.step);
  double t = t0;
  Vec3 a_prev = anchor_W(t);
  while (t < t1 - 1e-12) {
    const double h = std::min(step, t1 - t);
    t += h;
    x.v_W += h * (g - prm.drag_rate * x.v_W);
    x.p_W += h * x.v_W;
    const Vec3 a = anchor_W(t);
    const Vec3 d = x.p_W - a;
    const double len = d.norm();
    if (len > prm.length && len > 1e-9) {
      // Taut: back onto the sphere, and no velocity away from the anchor relative to it.
      const Vec3 u = d / len;
      x.p_W = a + prm.length * u;
      const Vec3 v_anchor = (a - a_prev) / h;
      const double out = (x.v_W - v_anchor).dot(u);
      if (out > 0) x.v_W -= out * u;
    }
    a_prev = a;
  }
  return x;
}

std::string TetheredBallFitOptions::Validate() const {
  if (!(window_s > 0)) return "window_s must be positive";
  if (min_fixes < 2) return "min_fixes must be at least 2";
  if (max_iterations < 1 || max_damping_raises < 1) return "max_iterations and max_damping_raises must be at least 1";
  if (!(sigma_across_m > 0) || !(sigma_along_m > 0) || !(range_error > 0)) return "the fixes' errors must be positive";
  if (!(step_tolerance >= 0) || !(cost_tolerance >= 0)) return "the tolerances must not be negative";
  return "";
}

// One fit's window of fixes, its axes, its anchor and the model's map from the unknowns (the
// tether's swing angles at t_a, fore-aft about `across` and sideways, and their rates) to the
// ball's state. As angles, every direction of the tether is one smooth point: as components, a
// tether swung near the horizontal, as after the lemniscate's turns, sat at their bound.
struct TetheredBallFitter::Problem {
  const std::vector<TetherFix>& fixes;
  const std::function<Vec3(double)>& shift;
  const TetheredBallParams& prm;
  size_t first = 0;
  Eigen::Index n = 0;
  Vec3 f = Vec3::UnitX(), across = Vec3::UnitY(), up = Vec3::UnitZ();
  Vec3 base = Vec3::Zero();
  double t_a = 0;
  // The anchor at each integration step of the window, in the order Residuals' predictions ask
  // for it: the steps' times depend on the fixes' times alone, never on the unknowns, so every
  // evaluation after the first replays them (the path is not evaluated again). Filled by the
  // first Residuals.
  mutable std::vector<Vec3> anchor_steps = {};

  Vec3 Anchor(double t) const { return Vec3(base + shift(t)); }
  Vec3 AnchorVelocity(double t) const { return Vec3((Anchor(t + 0.01) - Anchor(t - 0.01)) / 0.02); }
  Vec3 Direction(double al, double be) const {
    return Vec3(std::sin(al) * std::cos(be) * f + std::sin(be) * across - std::cos(al) * std::cos(be) * up);
  }
  // The direction's derivatives by the two angles.
  std::pair<Vec3, Vec3> DDirection(double al, double be) const {
    return {std::cos(al) * std::cos(be) * f + std::sin(al) * std::cos(be) * up,
            -std::sin(al) * std::sin(be) * f + std::cos(be) * across + std::cos(al) * std::sin(be) * up};
  }
  BallState State(const Eigen::Vector4d& x) const {
    const auto [d_al, d_be] = DDirection(x(0), x(1));
    BallState s;
    s.p_W = Anchor(t_a) + prm.length * Direction(x(0), x(1));
    s.v_W = AnchorVelocity(t_a) + prm.length * (x(2) * d_al + x(3) * d_be);
    return s;
  }
  // The unknowns of a ball state at t_a, relative to the anchor.
  Eigen::Vector4d ParamsOf(const BallState& b) const {
    const Vec3 r = (b.p_W - Anchor(t_a)) / prm.length;
    const double be = std::asin(std::clamp(r.dot(across), -1.0, 1.0));
    const double al = std::atan2(r.dot(f), std::max(1e-6, -r.dot(up)));
    Eigen::Vector4d x;
    x << al, be, 0, 0;
    // The rates from the velocity relative to the anchor, by the direction's derivatives.
    const Vec3 rv = (b.v_W - AnchorVelocity(t_a)) / prm.length;
    const auto [d_al, d_be] = DDirection(al, be);
    x(2) = rv.dot(d_al) / std::max(1e-3, d_al.squaredNorm());
    x(3) = rv.dot(d_be) / std::max(1e-3, d_be.squaredNorm());
    return x;
  }
};

TetheredBallFitter::TetheredBallFitter(const TetheredBallFitOptions& options) : options_(options) {}

std::optional<TetheredBallEstimate> TetheredBallFitter::Fail(SolverTermination why, const std::string& message) {
  summary_.termination = why;
  summary_.message = message;
  return std::nullopt;
}

void TetheredBallFitter::Residuals(const Problem& p, const Eigen::Vector4d& x, Eigen::VectorXd& r) const {
  r.resize(3 * p.n);
  BallState s = p.State(x);
  double t = p.t_a;
  const bool record = p.anchor_steps.empty();
  size_t next = 0;
  const std::function<Vec3(double)> anchor = [&p, &next, record](double tt) {
    if (record) p.anchor_steps.push_back(p.Anchor(tt));
    return p.anchor_steps[next++];
  };
  for (Eigen::Index i = 0; i < p.n; ++i) {
    const TetherFix& fx = p.fixes[p.first + static_cast<size_t>(i)];
    s = PredictTetheredBall(s, t, fx.t, anchor, p.prm);
    t = fx.t;
    const Vec3 e = fx.ball_W - s.p_W;
    const ErrorAxes& w = axes_[static_cast<size_t>(i)];
    r(3 * i) = e.dot(w.across) / options_.sigma_across_m;
    r(3 * i + 1) = e.dot(w.up) / options_.sigma_across_m;
    r(3 * i + 2) = e.dot(w.along) / w.sigma_along;
  }
}

// Levenberg-Marquardt from x: a step is taken only when it lowers the cost (plain Gauss-Newton
// steps from a poor start threw the swing's rate to tens of metres a second). Empty when the
// linear algebra gives a non-finite step.
std::optional<TetheredBallFitter::Start> TetheredBallFitter::Solve(const Problem& p, Eigen::Vector4d x) {
  Residuals(p, x, r_);
  Start out;
  double cost = r_.squaredNorm(), lambda = 1e-3;
  out.initial_cost = cost;
  J_.resize(r_.size(), 4);
  for (int it = 0; it < options_.max_iterations; ++it) {
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d xp = x;
      const double h = k < 2 ? 1e-4 : 1e-3;
      xp(k) += h;
      Residuals(p, xp, r_probe_);
      J_.col(k) = (r_probe_ - r_) / h;
    }
    const Eigen::Matrix4d JtJ = J_.transpose() * J_;
    const Eigen::Vector4d g = J_.transpose() * r_;
    bool stepped = false;
    for (int tries = 0; tries < options_.max_damping_raises && !stepped; ++tries) {
      Eigen::Matrix4d A = JtJ;
      A.diagonal() += lambda * (JtJ.diagonal().array() + 1e-6).matrix();
      const Eigen::Vector4d dx = -A.ldlt().solve(g);
      if (!dx.allFinite()) return std::nullopt;
      const Eigen::Vector4d xn = x + dx;
      Residuals(p, xn, r_trial_);
      const double cn = r_trial_.squaredNorm();
      if (cn >= cost) {
        lambda *= 4;
        continue;
      }
      const bool small = dx.norm() < options_.step_tolerance || cost - cn < options_.cost_tolerance * cost;
      x = xn, cost = cn, lambda = std::max(1e-7, lambda / 3), stepped = true;
      r_.swap(r_trial_);
      ++out.iterations;
      if (small) {
        out.x = x, out.cost = cost, out.termination = SolverTermination::kConverged;
        return out;
      }
    }
    if (!stepped) {
      out.termination = SolverTermination::kNoDecrease;
      break;
    }
  }
  out.x = x, out.cost = cost;
  return out;
}

std::optional<TetheredBallEstimate> TetheredBallFitter::Fit(const std::vector<TetherFix>& fixes, const Vec3& along_W,
                                                            const std::function<Vec3(double)>& shift,
                                                            const TetheredBallParams& prm,
                                                            const TetheredBallEstimate* previous) {
  summary_ = SolverSummary();
  if (const std::string why = options_.Validate(); !why.empty()) return Fail(SolverTermination::kInvalidOptions, why);
  Problem p{fixes, shift, prm};
  // The window: the fixes of the last window_s seconds.
  if (fixes.empty()) return Fail(SolverTermination::kTooFewPoints, "no fixes");
  const double t_k = fixes.back().t;
  p.first = fixes.size();
  while (p.first > 0 && t_k - fixes[p.first - 1].t <= options_.window_s) --p.first;
  if (fixes.size() - p.first < options_.min_fixes)
    return Fail(SolverTermination::kTooFewPoints, std::to_string(fixes.size() - p.first) + " fixes in the window");
  p.n = static_cast<Eigen::Index>(fixes.size() - p.first);
  p.t_a = fixes[p.first].t;
  // The axes: the line of approach, level.
  p.f = along_W;
  p.f.z() = 0;
  if (!(p.f.norm() >= 1e-6)) return Fail(SolverTermination::kBadInput, "no horizontal line of approach");
  p.f.normalize();
  p.up = Vec3::UnitZ();
  p.across = p.up.cross(p.f);
  // The anchor: the drone's sightings in the window, brought to a common time along its path.
  int drones = 0;
  for (size_t i = p.first; i < fixes.size(); ++i)
    if (fixes[i].has_drone) p.base += fixes[i].drone_W - shift(fixes[i].t), ++drones;
  if (drones > 0) {
    p.base /= drones;
  } else if (previous && t_k - previous->t < options_.window_s) {
    // None in the window (close in, the drone above the ball leaves the camera's view): the last
    // fit's anchor, carried on along its path.
    p.base = previous->anchor_W - shift(previous->t);
  } else {
    return Fail(SolverTermination::kNoAnchor, "no drone in the window and no last fit");
  }
  // Each fix's error axes: along its ray (the range, a few per cent) and across it.
  axes_.clear();
  for (size_t i = p.first; i < fixes.size(); ++i) {
    const TetherFix& fx = fixes[i];
    ErrorAxes w{p.f, p.across, p.up, options_.sigma_along_m};
    const Vec3 ray = fx.ball_W - fx.camera_W;
    if (fx.has_camera && ray.norm() > 1e-3 && ray.normalized().cross(p.up).norm() > 1e-3) {
      w.along = ray.normalized();
      w.across = p.up.cross(w.along).normalized();
      w.up = w.along.cross(w.across);
      w.sigma_along = std::max(options_.sigma_across_m, options_.range_error * ray.norm());
    }
    axes_.push_back(w);
  }
  // Starts: the direction from the first fixes' ball minus the anchor, at the rate between them;
  // and the last frame's trajectory, carried to this window's start.
  std::vector<Eigen::Vector4d> starts;
  {
    const size_t j = std::min(fixes.size() - 1, p.first + 3);
    const double dt = fixes[j].t - p.t_a;
    BallState b0{fixes[p.first].ball_W, p.AnchorVelocity(p.t_a)};
    if (dt > 1e-3) b0.v_W = (fixes[j].ball_W - fixes[p.first].ball_W) / dt;
    starts.push_back(p.ParamsOf(b0));
  }
  const auto anchor = [&p](double t) { return p.Anchor(t); };
  if (previous && previous->t_start <= p.t_a && p.t_a - previous->t_start < options_.window_s)
    starts.push_back(p.ParamsOf(PredictTetheredBall(previous->start, previous->t_start, p.t_a, anchor, prm)));
  std::optional<Start> best;
  for (const Eigen::Vector4d& x0 : starts) {
    const std::optional<Start> x = Solve(p, x0);
    if (x) summary_.iterations += x->iterations;
    if (x && x->cost < (best ? best->cost : 1e300)) best = x;
  }
  if (!best) return Fail(SolverTermination::kNonFinite, "a non-finite step from every start");
  summary_.termination = best->termination;
  summary_.initial_cost = best->initial_cost;
  summary_.final_cost = best->cost;
  summary_.message = std::string(ToString(best->termination)) + ": cost " + std::to_string(best->initial_cost) +
                     " -> " + std::to_string(best->cost) + " over " + std::to_string(p.n) + " fixes";
  TetheredBallEstimate e;
  e.t = t_k;
  e.t_start = p.t_a;
  e.start = p.State(best->x);
  e.ball = PredictTetheredBall(e.start, p.t_a, t_k, anchor, prm);
  e.anchor_W = p.Anchor(t_k);
  e.cost = best->cost / static_cast<double>(p.n);
  return e;
}

std::optional<TetheredBallEstimate> FitTetheredBall(const std::vector<TetherFix>& fixes, const Vec3& along_W,
                                                    const std::function<Vec3(double)>& anchor_shift_W,
                                                    const TetheredBallParams& params, double window,
                                                    const TetheredBallEstimate* previous) {
  TetheredBallFitOptions o;
  o.window_s = window;
  TetheredBallFitter fitter(o);
  return fitter.Fit(fixes, along_W, anchor_shift_W, params, previous);
}

}  // namespace interceptor
