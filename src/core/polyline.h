// The nearest point of a closed polyline to a query point, found exactly and without visiting
// every segment.
//
// The segments are grouped in blocks of consecutive ones; each block keeps a ball that holds all
// its vertices (hence all its segments). A block whose ball lies farther from the query than the
// best segment found so far cannot hold the nearest one and is skipped. The blocks are visited in
// index order with a strict comparison, so the answer is the one a plain loop over every segment
// gives, ties included (the first of equal distances): `polyline_test` compares the two on
// random curves and points.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace interceptor {

template <int D>
class ClosedPolyline {
 public:
  using Point = Eigen::Matrix<double, D, 1>;

  struct Nearest {
    std::size_t segment = 0;  // from vertex `segment` to the next (the last closes the loop)
    double t = 0;             // along that segment, in [0, 1]
    double distance_sq = std::numeric_limits<double>::infinity();  // [m^2]
  };

  ClosedPolyline() = default;
  explicit ClosedPolyline(std::vector<Point> vertices) { Assign(std::move(vertices)); }

  // Takes the vertices and groups them.
  void Assign(std::vector<Point> vertices) {
    vertices_ = std::move(vertices);
    const std::size_t n = vertices_.size();
    const std::size_t block =
        std::max<std::size_t>(8, static_cast<std::size_t>(std::sqrt(static_cast<double>(n)) / 1.5));
    blocks_.clear();
    for (std::size_t first = 0; first < n; first += block) {
      const std::size_t end = std::min(n, first + block);
      Block b;
      b.first = first;
      b.end = end;
      // The ball about the mean of the block's vertices and its segments' far ends.
      Point c = Point::Zero();
      for (std::size_t i = first; i <= end; ++i) c += vertices_[i % n];
      b.center = c / static_cast<double>(end - first + 1);
      for (std::size_t i = first; i <= end; ++i) b.radius = std::max(b.radius, (vertices_[i % n] - b.center).norm());
      blocks_.push_back(b);
    }
  }

  const std::vector<Point>& vertices() const { return vertices_; }
  bool empty() const { return vertices_.empty(); }

  // The nearest point on the polyline (distance_sq infinite for an empty one).
  Nearest NearestTo(const Point& p) const {
    Nearest best;
    if (vertices_.empty()) return best;
    // A first bound from the block whose ball is nearest, then every block in order. The first
    // kGapsKept gaps are kept from the first pass for the second (the same numbers either way).
    std::array<double, kGapsKept> kept;
    const auto gap_of = [&](std::size_t k) { return k < kGapsKept ? kept[k] : Gap(blocks_[k], p); };
    std::size_t seed = 0;
    double seed_gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < blocks_.size(); ++k) {
      const double gap = Gap(blocks_[k], p);
      if (k < kGapsKept) kept[k] = gap;
      if (gap < seed_gap) seed_gap = gap, seed = k;
    }
    Nearest bound;
    Scan(blocks_[seed], p, bound);
    for (std::size_t k = 0; k < blocks_.size(); ++k) {
      const double gap = std::max(0.0, gap_of(k) - kSlack);
      if (gap * gap > std::min(bound.distance_sq, best.distance_sq)) continue;
      Scan(blocks_[k], p, best);
    }
    return best;
  }

 private:
  // Rounding in the ball's distance is far below this [m]; it keeps a block holding the nearest
  // segment from being skipped by it.
  static constexpr double kSlack = 1e-9;
  // Gaps NearestTo keeps on its stack: all of them for up to 5,000 vertices (1.5 sqrt(n) blocks).
  static constexpr std::size_t kGapsKept = 128;

  struct Block {
    std::size_t first = 0, end = 0;  // segments [first, end)
    Point center = Point::Zero();
    double radius = 0;
  };

  // How far outside the block's ball p lies (negative inside).
  static double Gap(const Block& b, const Point& p) { return (p - b.center).norm() - b.radius; }

  void Scan(const Block& b, const Point& p, Nearest& best) const {
    const std::size_t n = vertices_.size();
    for (std::size_t i = b.first; i < b.end; ++i) {
      const Point& a = vertices_[i];
      const Point ab = vertices_[(i + 1) % n] - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d2 = (a + t * ab - p).squaredNorm();
      if (d2 < best.distance_sq) best = {i, t, d2};
    }
  }

  std::vector<Point> vertices_;
  std::vector<Block> blocks_;
};

}  // namespace interceptor
