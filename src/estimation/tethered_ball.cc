#include "estimation/tethered_ball.h"

#include <algorithm>
#include <cmath>
#include <utility>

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
constexpr double kRangeError = 0.05;   // a fix's range error over its range, when its ray is known
constexpr int kIterations = 12;
constexpr int kMaxTries = 6;      // raisings of the damping in one iteration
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
  if (drones > 0) {
    base /= drones;
  } else if (previous && t_k - previous->t < window) {
    // None in the window (close in, the drone above the ball leaves the camera's view): the last
    // fit's anchor, carried on along its path.
    base = previous->anchor_W - shift(previous->t);
  } else {
    return std::nullopt;
  }
  const auto anchor = [&](double t) { return Vec3(base + shift(t)); };
  const double t_a = fixes[first].t;
  const double L = prm.length;
  const auto v_anchor = [&](double t) { return Vec3((anchor(t + 0.01) - anchor(t - 0.01)) / 0.02); };
  // Parameters: the tether's swing angles at t_a, fore-aft (about `across`) and sideways, and
  // their rates. (As angles, every direction of the tether is one smooth point: as components,
  // a tether swung near the horizontal, as after the lemniscate's turns, sat at their bound.)
  using P = Eigen::Vector4d;
  const auto direction = [&](double al, double be) {
    return Vec3(std::sin(al) * std::cos(be) * f + std::sin(be) * across - std::cos(al) * std::cos(be) * up);
  };
  // Its derivatives by the two angles.
  const auto d_direction = [&](double al, double be) {
    return std::pair<Vec3, Vec3>(std::cos(al) * std::cos(be) * f + std::sin(al) * std::cos(be) * up,
                                 -std::sin(al) * std::sin(be) * f + std::cos(be) * across + std::cos(al) * std::sin(be) * up);
  };
  const auto state = [&](const P& x) {
    const double al = x(0), be = x(1);
    const auto [d_al, d_be] = d_direction(al, be);
    BallState s;
    s.p_W = anchor(t_a) + L * direction(al, be);
    s.v_W = v_anchor(t_a) + L * (x(2) * d_al + x(3) * d_be);
    return s;
  };
  const auto n = static_cast<Eigen::Index>(fixes.size() - first);
  // Each fix's error axes: along its ray (the range, a few per cent) and across it.
  struct Frame {
    Vec3 along, across, up;
    double sigma_along;
  };
  std::vector<Frame> frames;
  for (size_t i = first; i < fixes.size(); ++i) {
    const TetherFix& fx = fixes[i];
    Frame w{f, across, up, kSigmaAlong};
    const Vec3 ray = fx.ball_W - fx.camera_W;
    if (fx.has_camera && ray.norm() > 1e-3 && ray.normalized().cross(up).norm() > 1e-3) {
      w.along = ray.normalized();
      w.across = up.cross(w.along).normalized();
      w.up = w.along.cross(w.across);
      w.sigma_along = std::max(kSigmaAcross, kRangeError * ray.norm());
    }
    frames.push_back(w);
  }
  const auto residuals = [&](const P& x) {
    Eigen::VectorXd r(3 * n);
    BallState s = state(x);
    double t = t_a;
    for (Eigen::Index i = 0; i < n; ++i) {
      const TetherFix& fx = fixes[first + static_cast<size_t>(i)];
      s = PredictTetheredBall(s, t, fx.t, anchor, prm);
      t = fx.t;
      const Vec3 e = fx.ball_W - s.p_W;
      const Frame& w = frames[static_cast<size_t>(i)];
      r(3 * i) = e.dot(w.across) / kSigmaAcross;
      r(3 * i + 1) = e.dot(w.up) / kSigmaAcross;
      r(3 * i + 2) = e.dot(w.along) / w.sigma_along;
    }
    return r;
  };
  // Levenberg-Marquardt: a step is taken only when it lowers the cost (plain Gauss-Newton
  // steps from a poor start threw the swing's rate to tens of metres a second).
  const auto solve = [&](P x) {
    Eigen::VectorXd r = residuals(x);
    double cost = r.squaredNorm(), lambda = 1e-3;
    for (int it = 0; it < kIterations; ++it) {
      Eigen::MatrixXd J(r.size(), 4);
      for (int k = 0; k < 4; ++k) {
        P xp = x;
        const double h = k < 2 ? 1e-4 : 1e-3;
        xp(k) += h;
        J.col(k) = (residuals(xp) - r) / h;
      }
      const Eigen::Matrix4d JtJ = J.transpose() * J;
      const P g = J.transpose() * r;
      bool stepped = false;
      for (int tries = 0; tries < kMaxTries && !stepped; ++tries) {
        Eigen::Matrix4d A = JtJ;
        A.diagonal() += lambda * (JtJ.diagonal().array() + 1e-6).matrix();
        const P dx = -A.ldlt().solve(g);
        if (!dx.allFinite()) return std::optional<std::pair<P, double>>();
        const P xn = x + dx;
        const Eigen::VectorXd rn = residuals(xn);
        const double cn = rn.squaredNorm();
        if (cn < cost) {
          const bool small = dx.norm() < 1e-5 || cost - cn < 1e-6 * cost;
          x = xn, r = rn, cost = cn, lambda = std::max(1e-7, lambda / 3), stepped = true;
          if (small) return std::optional<std::pair<P, double>>({x, cost});
        } else {
          lambda *= 4;
        }
      }
      if (!stepped) break;
    }
    return std::optional<std::pair<P, double>>({x, cost});
  };
  // The parameters of a ball state at t_a, relative to the anchor.
  const auto params_of = [&](const BallState& b) {
    const Vec3 r = (b.p_W - anchor(t_a)) / L;
    const double be = std::asin(std::clamp(r.dot(across), -1.0, 1.0));
    const double al = std::atan2(r.dot(f), std::max(1e-6, -r.dot(up)));
    P x;
    x << al, be, 0, 0;
    // The rates from the velocity relative to the anchor, by the direction's derivatives.
    const Vec3 rv = (b.v_W - v_anchor(t_a)) / L;
    const auto [d_al, d_be] = d_direction(al, be);
    x(2) = rv.dot(d_al) / std::max(1e-3, d_al.squaredNorm());
    x(3) = rv.dot(d_be) / std::max(1e-3, d_be.squaredNorm());
    return x;
  };
  // Start: the direction from the first fixes' ball minus the anchor, at the rate between them.
  std::vector<P> starts;
  {
    const size_t j = std::min(fixes.size() - 1, first + 3);
    const double dt = fixes[j].t - t_a;
    BallState b0{fixes[first].ball_W, v_anchor(t_a)};
    if (dt > 1e-3) b0.v_W = (fixes[j].ball_W - fixes[first].ball_W) / dt;
    starts.push_back(params_of(b0));
  }
  // ... and the last frame's trajectory, carried to this window's start.
  if (previous && previous->t_start <= t_a && t_a - previous->t_start < window)
    starts.push_back(params_of(PredictTetheredBall(previous->start, previous->t_start, t_a, anchor, prm)));
  std::optional<P> best;
  double best_cost = 1e300;
  for (const P& x0 : starts)
    if (const auto x = solve(x0))
      if (x->second < best_cost) best_cost = x->second, best = x->first;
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
