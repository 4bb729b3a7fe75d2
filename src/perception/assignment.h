// The Hungarian (Kuhn-Munkres) algorithm for the minimum-cost assignment of rows to columns of a
// rectangular cost matrix, O(n^3) with the shortest-augmenting-path formulation (Jonker-Volgenant
// potentials). Used by the multi-target tracker and by the evaluation's MOTA/IDF1 matching.
#pragma once

#include <vector>

namespace interceptor::perception {

// The cost callers give a pair outside their gate: large enough that no real pair costs as much,
// finite so that the solver still completes the assignment; such pairs are dropped afterwards.
constexpr double kGatedCost = 1e9;

// cost: rows x cols, row-major. Returns, for each row, the column assigned to it or -1 (when
// there are more rows than columns). Every finite cost is allowed; gating is the caller's.
std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols);

}  // namespace interceptor::perception
