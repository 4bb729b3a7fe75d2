#include "estimation/path_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/polyline.h"

namespace interceptor {

namespace {
constexpr int kCurveSamples = 720;       // curve resolution while fitting
constexpr double kCoverageRadius = 1.5;  // [m] a curve sample counts as covered this close to data
constexpr double kFiniteStep = 1e-4;
constexpr size_t kMaxFitPoints = 400;

// Parameters in the plane: centre (2), rotation, half-length, half-width.
using Params = Eigen::Matrix<double, 5, 1>;

// The buffers of one fit's curve evaluations, kept from one evaluation to the next.
struct CurveBuffers {
  std::vector<Vec3> plane, plane_moved;
  std::vector<Vec2> curve;
  ClosedPolyline<2> index;                          // of `curve`, for the residuals' nearest points
  std::vector<ClosedPolyline<2>::Nearest> nearest;  // each point's, from the last Residuals
};

// The curve of parameters q into b.curve (empty for a racetrack no longer than twice its width).
void CurvePoints(PathShape shape, const Params& q, CurveBuffers& b) {
  const double L = 2 * std::abs(q(3)), W = 2 * std::abs(q(4));
  b.curve.clear();
  if (shape == PathShape::kRacetrack && !(L > 2 * W)) return;
  FigureEightPlanePoints(shape, L, W, kCurveSamples, b.plane);
  const double c = std::cos(q(2)), s = std::sin(q(2));
  for (const Vec3& p : b.plane) b.curve.emplace_back(q(0) + c * p.x() - s * p.y(), q(1) + s * p.x() + c * p.y());
}

void Residuals(PathShape shape, const Params& q, const std::vector<Vec2>& pts, CurveBuffers& b, Eigen::VectorXd& r) {
  CurvePoints(shape, q, b);
  r.resize(static_cast<Eigen::Index>(pts.size()));
  if (b.curve.empty()) {
    r.setConstant(1e3);
    return;
  }
  b.index.Assign(b.curve);
  b.nearest.resize(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    b.nearest[i] = b.index.NearestTo(pts[i]);
    r(static_cast<Eigen::Index>(i)) = std::sqrt(b.nearest[i].distance_sq);
  }
}

// The plane curve's motion per unit of q(k) (k = 3 or 4, a half-extent), sample by sample: the
// curve moved by a forward step (a backward one where the forward one leaves no racetrack).
// Empty when neither step gives a curve.
std::vector<Vec2> ExtentDerivative(PathShape shape, const Params& q, int k, CurveBuffers& b) {
  std::vector<Vec2> d;
  const double h = kFiniteStep * std::max(1.0, std::abs(q(k)));
  for (const double step : {h, -h}) {
    Params qk = q;
    qk(k) += step;
    const double L = 2 * std::abs(qk(3)), W = 2 * std::abs(qk(4));
    if (shape == PathShape::kRacetrack && !(L > 2 * W)) continue;
    FigureEightPlanePoints(shape, L, W, kCurveSamples, b.plane_moved);
    d.resize(b.plane.size());
    for (size_t j = 0; j < d.size(); ++j) d[j] = (b.plane_moved[j] - b.plane[j]).head<2>() / step;
    return d;
  }
  return d;
}

// The residuals' Jacobian at q, from the nearest points the last Residuals(q) found. A residual
// is a distance to the curve, stationary along it at the nearest point, so its derivative is the
// curve's motion there (at the same curve parameter) along the unit vector from the point to the
// curve (the envelope theorem): exact for the centre and the rotation, a forward difference of the
// curve, not of 400 nearest-point searches, for the extents. path_fit_test's fits guard it.
void Jacobian(PathShape shape, const Params& q, const std::vector<Vec2>& pts, CurveBuffers& b, Eigen::MatrixXd& J) {
  J.setZero(static_cast<Eigen::Index>(pts.size()), 5);
  if (b.curve.empty()) return;
  const std::vector<Vec2> d_length = ExtentDerivative(shape, q, 3, b), d_width = ExtentDerivative(shape, q, 4, b);
  const Eigen::Rotation2Dd R(q(2));
  const Vec2 center(q(0), q(1));
  const size_t n = b.curve.size();
  const auto along = [](const std::vector<Vec2>& v, size_t j, size_t j1, double t) {
    return v.empty() ? Vec2::Zero().eval() : ((1 - t) * v[j] + t * v[j1]).eval();
  };
  for (size_t i = 0; i < pts.size(); ++i) {
    const ClosedPolyline<2>::Nearest& near = b.nearest[i];
    const double r = std::sqrt(near.distance_sq);
    if (!(r > 1e-12)) continue;  // on the curve: no direction to move it
    const size_t j = near.segment, j1 = (near.segment + 1) % n;
    const Vec2 c = (1 - near.t) * b.curve[j] + near.t * b.curve[j1];
    const Vec2 u = (c - pts[i]) / r;
    const Vec2 arm = c - center;
    const auto row = static_cast<Eigen::Index>(i);
    J(row, 0) = u.x();
    J(row, 1) = u.y();
    J(row, 2) = u.dot(Vec2(-arm.y(), arm.x()));
    J(row, 3) = u.dot(R * along(d_length, j, j1, near.t));
    J(row, 4) = u.dot(R * along(d_width, j, j1, near.t));
  }
}

}  // namespace

PlaneFit FitPlane(const std::vector<Vec3>& pts) {
  PlaneFit f;
  if (pts.size() < 3) return f;
  for (const Vec3& p : pts) f.centroid += p;
  f.centroid /= static_cast<double>(pts.size());
  Mat3 C = Mat3::Zero();
  for (const Vec3& p : pts) C += (p - f.centroid) * (p - f.centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> es(C);
  // Eigenvalues ascending: the normal is the least-spread direction, x the most.
  Vec3 n = es.eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  Vec3 x = es.eigenvectors().col(2);
  x = (x - x.dot(n) * n).normalized();
  f.normal = n;
  f.R_WP.col(0) = x;
  f.R_WP.col(1) = n.cross(x);
  f.R_WP.col(2) = n;
  f.rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)) / static_cast<double>(pts.size()));
  f.ok = es.eigenvalues()(1) > 1e-9;
  return f;
}

std::string PathFitParams::Validate() const {
  if (min_points < 6) return "min_points must be at least 6 (the curve has 5 unknowns)";
  if (max_iterations < 1 || max_damping_raises < 1) return "max_iterations and max_damping_raises must be at least 1";
  if (!(good_rms > 0) || !(good_coverage >= 0 && good_coverage <= 1))
    return "good_rms must be positive, good_coverage in [0, 1]";
  if (!(good_min_width >= 0)) return "good_min_width must be at least 0";
  if (!(cost_tolerance >= 0) || !(step_tolerance >= 0)) return "the tolerances must not be negative";
  return "";
}

namespace {

// At most kMaxFitPoints of the points, evenly subsampled, in the plane frame (the curve is fully
// determined long before that).
std::vector<Vec2> InPlane(const std::vector<Vec3>& pts_W, const PlaneFit& plane) {
  std::vector<Vec2> pts;
  const size_t stride = std::max<size_t>(1, pts_W.size() / kMaxFitPoints);
  for (size_t i = 0; i < pts_W.size(); i += stride)
    pts.push_back((plane.R_WP.transpose() * (pts_W[i] - plane.centroid)).head<2>());
  return pts;
}

// Centred, axis-aligned with the major spread, the extents from the data.
Params InitialGuess(PathShape shape, const std::vector<Vec2>& pts) {
  Params q;
  double hx = 0, hy = 0;
  for (const Vec2& p : pts) hx = std::max(hx, std::abs(p.x())), hy = std::max(hy, std::abs(p.y()));
  q << 0, 0, 0, hx, hy;
  if (shape == PathShape::kRacetrack && !(hx > 2 * hy)) q(3) = 2.05 * hy;
  return q;
}

// Levenberg-Marquardt with the Jacobian of the nearest points; q is the start and the result. A step
// is taken only when it lowers the cost (a non-finite one never does).
SolverSummary SolveLm(PathShape shape, const std::vector<Vec2>& pts, const PathFitParams& params, Params& q) {
  SolverSummary sum;
  sum.termination = SolverTermination::kMaxIterations;
  CurveBuffers buffers;
  Eigen::VectorXd r, rn;
  Residuals(shape, q, pts, buffers, r);
  Eigen::MatrixXd J;
  double cost = r.squaredNorm();
  sum.initial_cost = cost;
  double lambda = 1e-2;
  for (int it = 0; it < params.max_iterations; ++it) {
    Jacobian(shape, q, pts, buffers, J);  // the buffers hold q's curve: its Residuals was the last
    const Eigen::Matrix<double, 5, 5> A = J.transpose() * J;
    const Params g = J.transpose() * r;
    bool improved = false, converged = false;
    for (int tries = 0; tries < params.max_damping_raises && !improved; ++tries) {
      Eigen::Matrix<double, 5, 5> M = A;
      M.diagonal() += lambda * A.diagonal().cwiseMax(1e-6);
      const Params step = -M.ldlt().solve(g);
      const Params qn = q + step;
      Residuals(shape, qn, pts, buffers, rn);
      const double cn = rn.squaredNorm();
      if (cn >= cost) {
        lambda *= 4;
        continue;
      }
      improved = true;
      const double rel = (cost - cn) / std::max(cost, 1e-12);
      q = qn;
      r.swap(rn);
      cost = cn;
      lambda = std::max(lambda / 3, 1e-9);
      ++sum.iterations;
      converged = rel < params.cost_tolerance || step.norm() < params.step_tolerance;
    }
    if (converged) {
      sum.termination = SolverTermination::kConverged;
      break;
    }
    if (!improved) {
      sum.termination = SolverTermination::kNoDecrease;
      break;
    }
  }
  sum.final_cost = cost;
  return sum;
}

// The share of the curve with data near it.
double Coverage(PathShape shape, const Params& q, const std::vector<Vec2>& pts) {
  CurveBuffers b;
  CurvePoints(shape, q, b);
  const std::vector<Vec2>& curve = b.curve;
  int covered = 0;
  for (const Vec2& c : curve) {
    bool near = false;
    for (const Vec2& p : pts)
      if ((p - c).squaredNorm() < kCoverageRadius * kCoverageRadius) {
        near = true;
        break;
      }
    covered += near;
  }
  return curve.empty() ? 0.0 : static_cast<double>(covered) / static_cast<double>(curve.size());
}

}  // namespace

PathFit FitFigureEightShape(const std::vector<Vec3>& pts_W, PathShape shape, const PathFitParams& params) {
  PathFit fit;
  fit.points = static_cast<int>(pts_W.size());
  fit.params.shape = shape;
  const auto fail = [&fit](SolverTermination why, const std::string& message) {
    fit.summary.termination = why;
    fit.summary.message = message;
    return fit;
  };
  if (const std::string why = params.Validate(); !why.empty()) return fail(SolverTermination::kInvalidOptions, why);
  if (fit.points < params.min_points)
    return fail(SolverTermination::kTooFewPoints, "needs at least " + std::to_string(params.min_points) + " points");
  const PlaneFit plane = FitPlane(pts_W);
  if (!plane.ok) return fail(SolverTermination::kBadInput, "the points do not span a plane");
  const std::vector<Vec2> pts = InPlane(pts_W, plane);
  Params q = InitialGuess(shape, pts);
  fit.summary = SolveLm(shape, pts, params, q);
  fit.summary.message = std::string(ToString(fit.summary.termination)) + ": cost " +
                        std::to_string(fit.summary.initial_cost) + " -> " + std::to_string(fit.summary.final_cost) +
                        " in " + std::to_string(fit.summary.iterations) + " steps";
  if (!fit.summary.usable()) return fit;
  fit.rms = std::sqrt(fit.summary.final_cost / static_cast<double>(pts.size()));
  // Back to W: the plane frame rotated in-plane by q(2), the centre shifted in-plane.
  const Mat3 R = plane.R_WP * RotZ(q(2));
  fit.params.center = plane.centroid + plane.R_WP * Vec3(q(0), q(1), 0);
  fit.params.length = 2 * std::abs(q(3));
  fit.params.width = 2 * std::abs(q(4));
  fit.params.orientation = EulerZYXFromRotation(R);
  fit.coverage = Coverage(shape, q, pts);
  fit.good =
      fit.rms < params.good_rms && fit.coverage > params.good_coverage && fit.params.width >= params.good_min_width;
  return fit;
}

PathFit FitFigureEight(const std::vector<Vec3>& pts, const PathFitParams& params) {
  const PathFit a = FitFigureEightShape(pts, PathShape::kLemniscate, params);
  const PathFit b = FitFigureEightShape(pts, PathShape::kRacetrack, params);
  if (!a.summary.usable()) return b.summary.usable() ? b : a;
  if (!b.summary.usable()) return a;
  return b.rms < a.rms ? b : a;
}

}  // namespace interceptor
