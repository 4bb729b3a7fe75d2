#include "guidance/geofence.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace interceptor {

namespace {
constexpr double kCoplanarCos = 0.999999;  // faces whose normals agree this well are merged
constexpr double kFloorNormal = 0.9;       // a face whose outward normal points this far down is the floor
}  // namespace

Geofence::Geofence(const std::vector<Vec3>& points, const GeofenceParams& params) : params_(params) {
  if (points.size() < 4) {
    reason_ = "a 3-D hull needs at least 4 points";
    return;
  }
  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_qh;
  qhT* qh = &qh_qh;
  char* errbuf = nullptr;
  size_t errlen = 0;
  FILE* err = open_memstream(&errbuf, &errlen);
  QHULL_LIB_CHECK
  qh_zero(qh, err);
  char options[] = "qhull Qt";
  const int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, options, nullptr, err);
  if (code == 0) {
    facetT* facet = nullptr;
    FORALLfacets {
      const HullFace f{Vec3(facet->normal[0], facet->normal[1], facet->normal[2]), facet->offset};
      // Qt triangulates: keep one plane per face of the hull.
      const bool dup = std::any_of(faces_.begin(), faces_.end(), [&](const HullFace& g) {
        return g.normal.dot(f.normal) > kCoplanarCos && std::abs(g.offset - f.offset) < 1e-6;
      });
      if (!dup) faces_.push_back(f);
    }
    ok_ = true;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(err);
  if (!ok_) reason_ = std::string("qhull failed: ") + (errbuf ? errbuf : "");
  std::free(errbuf);
}

Geofence Geofence::ForArena(const Vec3& size, const Pose& X_WA, const GeofenceParams& params) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(X_WA.apply(
        Vec3((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 1.0 : 0.0) * size.z())));
  return Geofence(corners, params);
}

double Geofence::Clearance(const Vec3& p) const {
  double c = std::numeric_limits<double>::infinity();
  for (const HullFace& f : faces_) c = std::min(c, DistanceInside(f, p));
  return c;
}

Vec3 Geofence::Filter(const Vec3& p, const Vec3& v_cmd) const {
  Vec3 v = v_cmd;
  for (const HullFace& f : faces_) {
    const double d = DistanceInside(f, p);
    const bool floor = f.normal.z() < -kFloorNormal;
    const double margin = floor ? params_.floor_margin : params_.margin;
    const double keep_out = floor ? params_.floor_keep_out : params_.keep_out;
    // Repulsion from the nearest point of the face, inside the margin.
    if (d < margin) v -= params_.repulsion_gain * (margin - d) * f.normal;
    // The fastest outward speed from which the vehicle still stops before keep_out: braking at
    // brake_accel after covering speed * lag while its autopilot responds.
    const double room = std::max(0.0, d - keep_out);
    const double a = params_.brake_accel, tau = params_.response_lag;
    const double v_max = -a * tau + std::sqrt(a * a * tau * tau + 2 * a * room);
    const double out = v.dot(f.normal);
    if (out > v_max) v -= (out - v_max) * f.normal;
  }
  return v;
}

}  // namespace interceptor
