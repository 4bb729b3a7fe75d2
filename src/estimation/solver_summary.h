// What an estimation solver says when it stops, as Ceres's Solver::Summary does: why it stopped,
// how far it went, and the cost before and after. Every fit of estimation/ returns one.
#pragma once

#include <string>

namespace interceptor {

enum class SolverTermination {
  kConverged,       // the step or the cost's decrease fell below the tolerances
  kNoDecrease,      // no step lowered the cost, however damped: the start is a minimum to the solver
  kMaxIterations,   // the iteration budget ran out while the cost still fell
  kTooFewPoints,    // the data cannot determine the unknowns
  kNoAnchor,        // a model's fixed part is unknown (the tethered ball: no drone seen, no last fit)
  kBadInput,        // a degenerate input (a zero direction, a non-finite value)
  kNonFinite,       // the linear algebra produced a non-finite step
  kInvalidOptions,  // the options did not validate
};
const char* ToString(SolverTermination t);

struct SolverSummary {
  SolverTermination termination = SolverTermination::kTooFewPoints;
  int iterations = 0;       // accepted steps, over all starts
  double initial_cost = 0;  // the best start's cost before the first step
  double final_cost = 0;    // the cost of the kept solution
  std::string message;      // a person's account of the above
  // A solution exists (the termination says how good it is).
  bool usable() const {
    return termination == SolverTermination::kConverged || termination == SolverTermination::kNoDecrease ||
           termination == SolverTermination::kMaxIterations;
  }
};

}  // namespace interceptor
