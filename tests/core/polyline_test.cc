#include "core/polyline.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/figure_eight.h"
#include "core/rng.h"

namespace interceptor {
namespace {

// Every segment in order, the first of equal distances kept: what NearestTo must reproduce.
template <int D>
typename ClosedPolyline<D>::Nearest BruteForce(const std::vector<Eigen::Matrix<double, D, 1>>& v,
                                               const Eigen::Matrix<double, D, 1>& p) {
  typename ClosedPolyline<D>::Nearest best;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& a = v[i];
    const Eigen::Matrix<double, D, 1> ab = v[(i + 1) % v.size()] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (a + t * ab - p).squaredNorm();
    if (d2 < best.distance_sq) best = {i, t, d2};
  }
  return best;
}

template <int D>
void ExpectSame(const typename ClosedPolyline<D>::Nearest& got, const typename ClosedPolyline<D>::Nearest& want) {
  EXPECT_EQ(got.segment, want.segment);
  EXPECT_EQ(got.t, want.t);  // bit for bit: the same arithmetic on the same segment
  EXPECT_EQ(got.distance_sq, want.distance_sq);
}

TEST(ClosedPolyline, MatchesEverySegmentOnRandomCurvesAndPoints) {
  Rng rng(17);
  for (int curve = 0; curve < 40; ++curve) {
    const int n = rng.UniformInt(3, 900);
    std::vector<Vec2> v;
    // A wobbly loop, sometimes with repeated vertices (zero-length segments).
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n, r = 10 + rng.Uniform(-3, 3);
      v.emplace_back(r * std::cos(a), 0.5 * r * std::sin(2 * a));
      if (rng.Uniform(0, 1) < 0.05) v.push_back(v.back());
    }
    const ClosedPolyline<2> line(v);
    for (int q = 0; q < 200; ++q) {
      const Vec2 p(rng.Uniform(-25, 25), rng.Uniform(-25, 25));
      ExpectSame<2>(line.NearestTo(p), BruteForce<2>(v, p));
    }
  }
}

TEST(ClosedPolyline, KeepsTheFirstOfEqualDistances) {
  // The centre of a regular polygon is as far from every side: the first side wins.
  std::vector<Vec2> v;
  for (int i = 0; i < 64; ++i) v.emplace_back(std::cos(i * std::numbers::pi / 32), std::sin(i * std::numbers::pi / 32));
  const ClosedPolyline<2> line(v);
  ExpectSame<2>(line.NearestTo(Vec2::Zero()), BruteForce<2>(v, Vec2::Zero()));
  // A square's corners repeated: points on its diagonal are as far from two sides.
  const std::vector<Vec2> square = {{0, 0}, {1, 0}, {1, 1}, {1, 1}, {0, 1}};
  const ClosedPolyline<2> sq(square);
  for (double s : {0.25, 0.5, 0.75}) ExpectSame<2>(sq.NearestTo(Vec2(s, s)), BruteForce<2>(square, Vec2(s, s)));
}

TEST(ClosedPolyline, MatchesEverySegmentOnTheEightsIn3d) {
  Rng rng(5);
  for (PathShape shape : {PathShape::kLemniscate, PathShape::kRacetrack}) {
    const FigureEightPath path({shape, Vec3(3, -2, 12), 60, 22, {0.3, 0.1, -0.2}});
    const ClosedPolyline<3> line(path.points());
    for (int q = 0; q < 300; ++q) {
      const Vec3 p(rng.Uniform(-40, 40), rng.Uniform(-30, 30), rng.Uniform(0, 25));
      ExpectSame<3>(line.NearestTo(p), BruteForce<3>(path.points(), p));
    }
  }
}

TEST(ClosedPolyline, EmptyAndSinglePoint) {
  const ClosedPolyline<2> empty;
  EXPECT_TRUE(std::isinf(empty.NearestTo(Vec2(1, 2)).distance_sq));
  const ClosedPolyline<2> one(std::vector<Vec2>{Vec2(1, 1)});
  EXPECT_DOUBLE_EQ(one.NearestTo(Vec2(4, 5)).distance_sq, 25);
}

}  // namespace
}  // namespace interceptor
