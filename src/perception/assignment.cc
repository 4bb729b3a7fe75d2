#include "perception/assignment.h"

#include <algorithm>
#include <limits>

namespace interceptor::perception {

namespace {
// The cost of (row, col), 0-based, of a row-major matrix `cols` wide.
double At(const std::vector<double>& cost, int cols, int row, int col) {
  return cost[static_cast<size_t>(row) * static_cast<size_t>(cols) + static_cast<size_t>(col)];
}
}  // namespace

std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols) {
  std::vector<int> result(static_cast<size_t>(rows), -1);
  if (rows == 0 || cols == 0) return result;
  // The algorithm wants n <= m: transpose when there are more rows than columns.
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  const auto a = [&](int i, int j) {  // 1-based
    return transpose ? At(cost, cols, j - 1, i - 1) : At(cost, cols, i - 1, j - 1);
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<size_t>(n + 1)), v(static_cast<size_t>(m + 1));
  std::vector<int> p(static_cast<size_t>(m + 1)), way(static_cast<size_t>(m + 1));
  std::vector<double> minv(static_cast<size_t>(m + 1));
  std::vector<char> used(static_cast<size_t>(m + 1));
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[static_cast<size_t>(j0)] = 1;
      const int i0 = p[static_cast<size_t>(j0)];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[static_cast<size_t>(j)]) continue;
        const double cur = a(i0, j) - u[static_cast<size_t>(i0)] - v[static_cast<size_t>(j)];
        if (cur < minv[static_cast<size_t>(j)]) minv[static_cast<size_t>(j)] = cur, way[static_cast<size_t>(j)] = j0;
        if (minv[static_cast<size_t>(j)] < delta) delta = minv[static_cast<size_t>(j)], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[static_cast<size_t>(j)]) {
          u[static_cast<size_t>(p[static_cast<size_t>(j)])] += delta;
          v[static_cast<size_t>(j)] -= delta;
        } else {
          minv[static_cast<size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<size_t>(j0)];
      p[static_cast<size_t>(j0)] = p[static_cast<size_t>(j1)];
      j0 = j1;
    } while (j0);
  }
  for (int j = 1; j <= m; ++j) {
    const int i = p[static_cast<size_t>(j)];
    if (i == 0) continue;
    if (transpose)
      result[static_cast<size_t>(j - 1)] = i - 1;
    else
      result[static_cast<size_t>(i - 1)] = j - 1;
  }
  return result;
}

}  // namespace interceptor::perception
