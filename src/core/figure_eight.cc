#include "core/figure_eight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"

namespace interceptor {

const char* ToString(PathShape shape) { return shape == PathShape::kLemniscate ? "lemniscate" : "racetrack"; }

bool ParsePathShape(const std::string& text, PathShape& shape) {
  if (text == "lemniscate") {
    shape = PathShape::kLemniscate;
    return true;
  }
  if (text == "racetrack") {
    shape = PathShape::kRacetrack;
    return true;
  }
  return false;
}

std::string FigureEightInvalidReason(const FigureEightParams& p) {
  if (!(p.length > 0) || !(p.width > 0)) return "length and width must be positive";
  if (!std::isfinite(p.length) || !std::isfinite(p.width)) return "length and width must be finite";
  if (p.shape == PathShape::kRacetrack && !(p.length > 2 * p.width))
    return "a racetrack eight needs length_m > 2 * width_m (two arcs of radius width/2 side by side)";
  return {};
}

namespace {

// Racetrack: arcs of radius r centred at (+-c, 0); legs through the origin at angle +-alpha.
void AppendRacetrack(double length, double width, int samples, std::vector<Vec3>& out) {
  const double r = width / 2;
  const double c = length / 2 - r;
  const double alpha = std::asin(r / c);
  const double d = std::sqrt(c * c - r * r);  // origin to tangent point
  const double arc_sweep = std::numbers::pi + 2 * alpha;
  const double leg = 2 * d;
  const double total = 2 * leg + 2 * arc_sweep * r;
  const double ds = total / samples;
  // Piece 1: leg from T4 = d(-cos, -sin) to T1 = d(cos, sin) through the origin.
  // Piece 2: right arc clockwise from T1 to T2 = d(cos, -sin).
  // Piece 3: leg from T2 through the origin to T3 = d(-cos, sin).
  // Piece 4: left arc counter-clockwise from T3 to T4.
  const Vec3 u1(std::cos(alpha), std::sin(alpha), 0), u2(-std::cos(alpha), std::sin(alpha), 0);
  // Angles of the tangent points seen from each arc centre.
  const double a_t1 = std::numbers::pi / 2 + alpha;  // T1 from (c,0): normal points up-left
  const double a_t3 = std::numbers::pi / 2 - alpha;  // T3 from (-c,0): normal points up-right
  for (int i = 0; i < samples; ++i) {
    double s = i * ds;
    if (s < leg) {
      out.push_back(-d * u1 + s * u1);
      continue;
    }
    s -= leg;
    if (s < arc_sweep * r) {
      const double a = a_t1 - s / r;
      out.push_back(Vec3(c + r * std::cos(a), r * std::sin(a), 0));
      continue;
    }
    s -= arc_sweep * r;
    if (s < leg) {
      out.push_back(Vec3(d * std::cos(alpha), -d * std::sin(alpha), 0) + s * u2);
      continue;
    }
    s -= leg;
    const double a = a_t3 + s / r;
    out.push_back(Vec3(-c + r * std::cos(a), r * std::sin(a), 0));
  }
}

}  // namespace

std::vector<Vec3> FigureEightPlanePoints(PathShape shape, double length, double width, int samples) {
  std::vector<Vec3> pts;
  FigureEightPlanePoints(shape, length, width, samples, pts);
  return pts;
}

void FigureEightPlanePoints(PathShape shape, double length, double width, int samples, std::vector<Vec3>& pts) {
  pts.clear();
  pts.reserve(static_cast<size_t>(samples));
  if (shape == PathShape::kLemniscate) {
    for (int i = 0; i < samples; ++i) {
      const double t = 2 * std::numbers::pi * i / samples;
      pts.push_back(Vec3(length / 2 * std::cos(t), width / 2 * std::sin(2 * t), 0));
    }
  } else {
    AppendRacetrack(length, width, samples, pts);
  }
}

FigureEightPath::FigureEightPath(const FigureEightParams& params, int samples) : params_(params) {
  INTERCEPTOR_CHECK(FigureEightInvalidReason(params).empty(), "invalid figure-eight parameters");
  INTERCEPTOR_CHECK(samples >= 16, "too few samples");
  R_plane_ = RotationFromEulerZYX(params.orientation);
  std::vector<Vec3> pts = FigureEightPlanePoints(params.shape, params.length, params.width, samples);
  for (Vec3& p : pts) p = params.center + R_plane_ * p;
  cumulative_.resize(pts.size() + 1, 0.0);
  for (size_t i = 0; i < pts.size(); ++i)
    cumulative_[i + 1] = cumulative_[i] + (pts[(i + 1) % pts.size()] - pts[i]).norm();
  const size_t n = pts.size();
  stretch_first_.resize(n);
  size_t i = 0;
  for (size_t k = 0; k < n; ++k) {
    const double s_k = length() * static_cast<double>(k) / static_cast<double>(n);
    while (i + 1 < n && cumulative_[i + 1] <= s_k) ++i;
    stretch_first_[k] = static_cast<int>(i);
  }
  polyline_.Assign(std::move(pts));
}

int FigureEightPath::SegmentAt(double s, double& frac) const {
  const double lap = length();
  s = std::fmod(s, lap);
  if (s < 0) s += lap;
  // The last i with cumulative_[i] <= s (as upper_bound finds it), walked to from its stretch's
  // first segment, a step or two away: the walk is exact whatever the start.
  const size_t n = points().size();
  size_t g = static_cast<size_t>(
      stretch_first_[std::min(n - 1, static_cast<size_t>(std::max(0.0, s / lap * static_cast<double>(n))))]);
  while (g > 0 && cumulative_[g] > s) --g;
  while (g < n && cumulative_[g + 1] <= s) ++g;
  const int i = std::clamp(static_cast<int>(g), 0, static_cast<int>(n) - 1);
  const double seg = cumulative_[static_cast<size_t>(i) + 1] - cumulative_[static_cast<size_t>(i)];
  frac = seg > 0 ? (s - cumulative_[static_cast<size_t>(i)]) / seg : 0.0;
  return i;
}

Vec3 FigureEightPath::Position(double s) const {
  double frac = 0;
  const int i = SegmentAt(s, frac);
  const Vec3& a = points()[static_cast<size_t>(i)];
  const Vec3& b = points()[(static_cast<size_t>(i) + 1) % points().size()];
  return a + frac * (b - a);
}

Vec3 FigureEightPath::Tangent(double s) const {
  double frac = 0;
  const int i = SegmentAt(s, frac);
  const Vec3& a = points()[static_cast<size_t>(i)];
  const Vec3& b = points()[(static_cast<size_t>(i) + 1) % points().size()];
  return (b - a).normalized();
}

double FigureEightPath::DistanceTo(const Vec3& p, double* s_nearest) const {
  const ClosedPolyline<3>::Nearest near = polyline_.NearestTo(p);
  if (s_nearest) {
    const Vec3 ab = points()[(near.segment + 1) % points().size()] - points()[near.segment];
    *s_nearest = cumulative_[near.segment] + near.t * ab.norm();
  }
  return std::sqrt(near.distance_sq);
}

double PathMotion::AheadTo(double s_point, double length) const {
  double ahead = std::fmod(dir * (s_point - s), length);
  if (ahead < 0) ahead += length;
  return ahead;
}

}  // namespace interceptor
