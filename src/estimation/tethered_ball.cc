#include "estimation/tethered_ball.h"

#include <algorithm>
#include <cmath>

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

namespace {

constexpr double kSigmaAcross = 0.03;  // [m] a fix across the line of approach and up
constexpr double kSigmaAlong = 0.5;    // [m] along it (the range)
constexpr int kIterations = 6;
constexpr size_t kMinWindowFixes = 8;

}  // namespace

std::optional<TetheredBallEstimate> FitTetheredBall(const std::vector<TetherFix>& fixes, const Vec3& along_W,
                                                    const std::function<Vec3(double)>& shift,
                                                    const TetheredBallParams& prm, double window,
                                                    const TetheredBallEstimate* previous) {
  if (fixes.empty()) return std::nullopt;
  const double t_k = fixes.back().t;
  size_t first = fixes.size();
  while (first > 0 && t_k - fixes[first - 1].t <= window) --first;
  if (fixes.size() - first < kMinWindowFixes) return std::nullopt;
  Vec3 f = along_W;
  f.z() = 0;
  if (f.norm() < 1e-6) return std::nullopt;
  f.normalize();
  const Vec3 up = Vec3::UnitZ(), across = up.cross(f);
  // The anchor: the drone's sightings in the window, brought to a common time along its path.
  Vec3 base = Vec3::Zero();
  int drones = 0;
  for (size_t i = first; i < fixes.size(); ++i)
    if (fixes[i].has_drone) base += fixes[i].drone_W - shift(fixes[i].t), ++drones;
  if (drones == 0) return std::nullopt;
  base /= drones;
  const auto anchor = [&](double t) { return Vec3(base + shift(t)); };
  const double t_a = fixes[first].t;
  const double L = prm.length;
  const auto v_anchor = [&](double t) { return Vec3((anchor(t + 0.01) - anchor(t - 0.01)) / 0.02); };
  // Parameters: the tether's direction (a, b: its components along and across over L) and their
  // rates at t_a; the ball hangs below its anchor.
  using P = Eigen::Vector4d;
  const auto state = [&](const P& x) {
    const double a = x(0), b = x(1), h2 = std::max(1e-6, 1 - a * a - b * b), c = -std::sqrt(h2);
    const double cd = -(a * x(2) + b * x(3)) / c;  // d/dt of -sqrt(1 - a^2 - b^2)
    BallState s;
    s.p_W = anchor(t_a) + L * (a * f + b * across + c * up);
    s.v_W = v_anchor(t_a) + L * (x(2) * f + x(3) * across + cd * up);
    return s;
  };
  const auto n = static_cast<Eigen::Index>(fixes.size() - first);
  const auto residuals = [&](const P& x) {
    Eigen::VectorXd r(3 * n);
    BallState s = state(x);
    double t = t_a;
    for (Eigen::Index i = 0; i < n; ++i) {
      const TetherFix& fx = fixes[first + static_cast<size_t>(i)];
      s = PredictTetheredBall(s, t, fx.t, anchor, prm);
      t = fx.t;
      const Vec3 e = fx.ball_W - s.p_W;
      r(3 * i) = e.dot(across) / kSigmaAcross;
      r(3 * i + 1) = e.dot(up) / kSigmaAcross;
      r(3 * i + 2) = e.dot(f) / kSigmaAlong;
    }
    return r;
  };
  const auto solve = [&](P x) {
    for (int it = 0; it < kIterations; ++it) {
      const Eigen::VectorXd r = residuals(x);
      Eigen::MatrixXd J(r.size(), 4);
      for (int k = 0; k < 4; ++k) {
        P xp = x;
        const double h = k < 2 ? 1e-4 : 1e-3;
        xp(k) += h;
        J.col(k) = (residuals(xp) - r) / h;
      }
      const P dx = -(J.transpose() * J + 1e-6 * Eigen::Matrix4d::Identity()).ldlt().solve(J.transpose() * r);
      if (!dx.allFinite()) return std::optional<P>();
      x += dx;
      x(0) = std::clamp(x(0), -0.99, 0.99);
      x(1) = std::clamp(x(1), -0.99, 0.99);
      if (dx.norm() < 1e-5) break;
    }
    return std::optional<P>(x);
  };
  // The parameters of a ball state at t_a, relative to the anchor.
  const auto params_of = [&](const BallState& b) {
    const Vec3 r = (b.p_W - anchor(t_a)) / L, rv = (b.v_W - v_anchor(t_a)) / L;
    P x;
    x << std::clamp(r.dot(f), -0.95, 0.95), std::clamp(r.dot(across), -0.95, 0.95), rv.dot(f), rv.dot(across);
    return x;
  };
  // Start: the direction from the first fixes' ball minus the anchor, at the rate between them.
  std::vector<P> starts;
  {
    P x = P::Zero();
    const Vec3 r0 = (fixes[first].ball_W - anchor(t_a)) / L;
    x(0) = std::clamp(r0.dot(f), -0.95, 0.95);
    x(1) = std::clamp(r0.dot(across), -0.95, 0.95);
    const size_t j = std::min(fixes.size() - 1, first + 3);
    const double dt = fixes[j].t - t_a;
    if (dt > 1e-3) {
      const Vec3 r1 = (fixes[j].ball_W - anchor(fixes[j].t)) / L;
      x(2) = (r1 - r0).dot(f) / dt;
      x(3) = (r1 - r0).dot(across) / dt;
    }
    starts.push_back(x);
  }
  // ... and the last frame's trajectory, carried to this window's start.
  if (previous && previous->t_start <= t_a && t_a - previous->t_start < window)
    starts.push_back(params_of(PredictTetheredBall(previous->start, previous->t_start, t_a, anchor, prm)));
  std::optional<P> best;
  double best_cost = 1e300;
  for (const P& x0 : starts)
    if (const auto x = solve(x0)) {
      const double cost = residuals(*x).squaredNorm();
      if (cost < best_cost) best_cost = cost, best = x;
    }
  if (!best) return std::nullopt;
  TetheredBallEstimate e;
  e.t = t_k;
  e.t_start = t_a;
  e.start = state(*best);
  e.ball = PredictTetheredBall(e.start, t_a, t_k, anchor, prm);
  e.anchor_W = anchor(t_k);
  e.cost = best_cost / static_cast<double>(n);
  return e;
}

}  // namespace interceptor
