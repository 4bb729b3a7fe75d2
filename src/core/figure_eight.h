// The target's figure-eight path, in two families:
//
//   lemniscate  the smooth eight of Gerono, x = L/2 cos t, y = W/2 sin 2t
//   racetrack   two arcs of radius W/2 centred at (+-(L-W)/2, 0), joined by straight legs that
//               cross at the centre, tangent to both arcs (needs L > 2 W)
//
// Both lie in a plane frame P (x along the length, y along the width, origin at the centre of
// the eight). The plane is placed in the arena frame A by a centre and ZYX angles. The path is
// stored as a dense closed polyline with an arc-length table, so that a body can be driven at a
// given speed (position by arc length s) and a fit can measure distances to it.
#pragma once

#include <string>
#include <vector>

#include "core/frames.h"
#include "core/polyline.h"

namespace interceptor {

enum class PathShape { kLemniscate, kRacetrack };

const char* ToString(PathShape shape);
// Parses "lemniscate" / "racetrack"; returns false for anything else.
bool ParsePathShape(const std::string& text, PathShape& shape);

struct FigureEightParams {
  PathShape shape = PathShape::kLemniscate;
  Vec3 center = {0, 0, 10};  // [m] centre of the eight in the frame it is placed in
  double length = 50;        // [m] extent along the plane's x
  double width = 20;         // [m] extent along the plane's y
  EulerZYX orientation;      // [rad] of the plane frame P relative to the placing frame
};

// Why a set of parameters cannot make a path; empty when they can.
std::string FigureEightInvalidReason(const FigureEightParams& params);

class FigureEightPath {
 public:
  static constexpr int kDefaultSamples = 4096;

  // Requires FigureEightInvalidReason(params) to be empty (checked; aborts otherwise).
  explicit FigureEightPath(const FigureEightParams& params, int samples = kDefaultSamples);

  double length() const { return cumulative_.back(); }  // [m] one lap
  // Position at arc length s [m] (wrapped to one lap), in the placing frame.
  Vec3 Position(double s) const;
  // Unit tangent at arc length s.
  Vec3 Tangent(double s) const;
  // The point of the path in the plane frame P (z = 0) for a sample index.
  const std::vector<Vec3>& points() const { return polyline_.vertices(); }
  const FigureEightParams& params() const { return params_; }
  // Distance from p to the polyline [m], and the arc length of the nearest point.
  double DistanceTo(const Vec3& p, double* s_nearest = nullptr) const;
  // Rotation R_XP of the plane frame into the placing frame.
  const Mat3& R_plane() const { return R_plane_; }

 private:
  int SegmentAt(double s, double& frac) const;

  FigureEightParams params_;
  Mat3 R_plane_;
  // The points in the placing frame, closed (back() != front()), and their nearest-segment index.
  ClosedPolyline<3> polyline_;
  std::vector<double> cumulative_;  // arc length at points()[i]; size points().size() + 1
  // The segment at the start of each of points().size() equal stretches of arc length, where
  // SegmentAt starts the walk to its segment (the one std::upper_bound would find:
  // figure_eight_test compares the two).
  std::vector<int> stretch_first_;
};

// Points of the eight in its own plane frame (z = 0), `samples` of them, in travel order.
std::vector<Vec3> FigureEightPlanePoints(PathShape shape, double length, double width, int samples);
// The same into `out`, its capacity kept (a solver evaluates the curve at every step).
void FigureEightPlanePoints(PathShape shape, double length, double width, int samples, std::vector<Vec3>& out);

// A motion round a path (the ball's round the fitted eight): arc length now, direction (+1 with
// increasing arc length) and speed.
struct PathMotion {
  double s = 0, dir = 1, speed = 0.5;
  // The arc length tau seconds on.
  double ArcAfter(double tau) const { return s + dir * speed * tau; }
  // How far ahead along its way arc length s_point is [m, 0 .. the path's length).
  double AheadTo(double s_point, double length) const;
};

}  // namespace interceptor
