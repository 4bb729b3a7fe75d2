#include "estimation/path_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace interceptor {

namespace {
constexpr int kCurveSamples = 720;        // curve resolution while fitting
constexpr double kCoverageRadius = 1.5;   // [m] a curve sample counts as covered this close to data
constexpr double kFiniteStep = 1e-4;
constexpr size_t kMaxFitPoints = 400;

// Parameters in the plane: centre (2), rotation, half-length, half-width.
using Params = Eigen::Matrix<double, 5, 1>;

std::vector<Vec2> CurvePoints(PathShape shape, const Params& q) {
  const double L = 2 * std::abs(q(3)), W = 2 * std::abs(q(4));
  std::vector<Vec2> out;
  if (shape == PathShape::kRacetrack && !(L > 2 * W)) return out;
  const auto pts = FigureEightPlanePoints(shape, L, W, kCurveSamples);
  const double c = std::cos(q(2)), s = std::sin(q(2));
  out.reserve(pts.size());
  for (const Vec3& p : pts) out.emplace_back(q(0) + c * p.x() - s * p.y(), q(1) + s * p.x() + c * p.y());
  return out;
}

// Distance from a point to a closed polyline.
double DistanceToCurve(const Vec2& p, const std::vector<Vec2>& curve) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = curve.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = curve[i];
    const Vec2 ab = curve[(i + 1) % n] - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).squaredNorm());
  }
  return std::sqrt(best);
}

Eigen::VectorXd Residuals(PathShape shape, const Params& q, const std::vector<Vec2>& pts) {
  const auto curve = CurvePoints(shape, q);
  Eigen::VectorXd r(pts.size());
  if (curve.empty()) {
    r.setConstant(1e3);
    return r;
  }
  for (size_t i = 0; i < pts.size(); ++i) r(static_cast<Eigen::Index>(i)) = DistanceToCurve(pts[i], curve);
  return r;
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

PathFit FitFigureEightShape(const std::vector<Vec3>& pts_W, PathShape shape, const PathFitParams& params) {
  PathFit fit;
  fit.points = static_cast<int>(pts_W.size());
  fit.params.shape = shape;
  if (fit.points < params.min_points) {
    fit.status = PathFit::Status::kTooFewPoints;
    fit.reason = "needs at least " + std::to_string(params.min_points) + " points";
    return fit;
  }
  const PlaneFit plane = FitPlane(pts_W);
  if (!plane.ok) {
    fit.status = PathFit::Status::kDegenerate;
    fit.reason = "the points do not span a plane";
    return fit;
  }
  // At most kMaxFitPoints, evenly subsampled: the curve is fully determined long before that.
  std::vector<Vec2> pts;
  const size_t stride = std::max<size_t>(1, pts_W.size() / kMaxFitPoints);
  for (size_t i = 0; i < pts_W.size(); i += stride)
    pts.push_back((plane.R_WP.transpose() * (pts_W[i] - plane.centroid)).head<2>());
  // Initial guess: centred, axis-aligned with the major spread, the extents from the data.
  Params q;
  double hx = 0, hy = 0;
  for (const Vec2& p : pts) hx = std::max(hx, std::abs(p.x())), hy = std::max(hy, std::abs(p.y()));
  q << 0, 0, 0, hx, hy;
  if (shape == PathShape::kRacetrack && !(hx > 2 * hy)) q(3) = 2.05 * hy;

  // Levenberg-Marquardt with forward-difference Jacobians.
  Eigen::VectorXd r = Residuals(shape, q, pts);
  double cost = r.squaredNorm();
  double lambda = 1e-2;
  int it = 0;
  for (; it < params.max_iterations; ++it) {
    Eigen::MatrixXd J(r.size(), 5);
    for (int k = 0; k < 5; ++k) {
      Params qk = q;
      const double h = kFiniteStep * std::max(1.0, std::abs(q(k)));
      qk(k) += h;
      J.col(k) = (Residuals(shape, qk, pts) - r) / h;
    }
    const Eigen::Matrix<double, 5, 5> A = J.transpose() * J;
    const Params g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, 5, 5> M = A;
      M.diagonal() += lambda * A.diagonal().cwiseMax(1e-6);
      const Params step = -M.ldlt().solve(g);
      const Params qn = q + step;
      const Eigen::VectorXd rn = Residuals(shape, qn, pts);
      const double cn = rn.squaredNorm();
      if (cn < cost) {
        improved = true;
        const double rel = (cost - cn) / std::max(cost, 1e-12);
        q = qn;
        r = rn;
        cost = cn;
        lambda = std::max(lambda / 3, 1e-9);
        if (rel < 1e-9 || step.norm() < 1e-7) it = params.max_iterations;  // converged
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  fit.iterations = it;
  fit.rms = std::sqrt(cost / static_cast<double>(pts.size()));
  // Back to W: the plane frame rotated in-plane by q(2), the centre shifted in-plane.
  const Mat3 R_in = RotZ(q(2));
  const Mat3 R = plane.R_WP * R_in;
  fit.params.center = plane.centroid + plane.R_WP * Vec3(q(0), q(1), 0);
  fit.params.length = 2 * std::abs(q(3));
  fit.params.width = 2 * std::abs(q(4));
  fit.params.orientation = EulerZYXFromRotation(R);
  // Coverage: the share of the curve with data near it.
  const auto curve = CurvePoints(shape, q);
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
  fit.coverage = curve.empty() ? 0.0 : static_cast<double>(covered) / static_cast<double>(curve.size());
  fit.status = PathFit::Status::kOk;
  fit.good = fit.rms < params.good_rms && fit.coverage > params.good_coverage;
  if (!fit.good) fit.reason = "residual or coverage not yet good enough";
  return fit;
}

PathFit FitFigureEight(const std::vector<Vec3>& pts, const PathFitParams& params) {
  const PathFit a = FitFigureEightShape(pts, PathShape::kLemniscate, params);
  const PathFit b = FitFigureEightShape(pts, PathShape::kRacetrack, params);
  if (a.status != PathFit::Status::kOk) return b.status == PathFit::Status::kOk ? b : a;
  if (b.status != PathFit::Status::kOk) return a;
  return b.rms < a.rms ? b : a;
}

}  // namespace interceptor
