#include "perception/assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace interceptor::perception {
namespace {

double Total(const std::vector<double>& c, int cols, const std::vector<int>& m) {
  double t = 0;
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i] >= 0) t += c[i * static_cast<size_t>(cols) + static_cast<size_t>(m[i])];
  return t;
}

TEST(Assignment, SquareHandWorked) {
  // The greedy choice (row 0 -> col 0, cost 1) is wrong: the optimum is 0->1, 1->0, 2->2 = 2+2+1.
  const std::vector<double> c = {1, 2, 9, 2, 8, 9, 9, 9, 1};
  const std::vector<int> m = SolveAssignment(c, 3, 3);
  EXPECT_EQ(m, (std::vector<int>{1, 0, 2}));
}

TEST(Assignment, MoreRowsThanColumnsLeavesOneUnassigned) {
  const std::vector<double> c = {5, 1, 0.5, 9, 4, 2};  // 3 rows, 2 cols: the optimum leaves row 2 out
  const std::vector<int> m = SolveAssignment(c, 3, 2);
  EXPECT_EQ(m, (std::vector<int>{1, 0, -1}));  // 1 + 0.5 beats 0.5 + 2 and 5 + 9
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 10);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 5, m = 4 + trial % 3;
    std::vector<double> c(static_cast<size_t>(n * m));
    for (double& x : c) x = u(rng);
    const std::vector<int> got = SolveAssignment(c, n, m);
    // Brute force over column permutations assigned to rows.
    std::vector<int> cols(static_cast<size_t>(std::max(n, m)));
    std::iota(cols.begin(), cols.end(), 0);
    double best = 1e18;
    do {
      double t = 0;
      for (int i = 0; i < n; ++i)
        if (cols[static_cast<size_t>(i)] < m) t += c[static_cast<size_t>(i * m + cols[static_cast<size_t>(i)])];
      best = std::min(best, t);
    } while (std::next_permutation(cols.begin(), cols.end()));
    EXPECT_NEAR(Total(c, m, got), best, 1e-9);
  }
}

}  // namespace
}  // namespace interceptor::perception
