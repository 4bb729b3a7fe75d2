#include "estimation/solver_summary.h"

namespace interceptor {

const char* ToString(SolverTermination t) {
  switch (t) {
    case SolverTermination::kConverged: return "converged";
    case SolverTermination::kNoDecrease: return "no_decrease";
    case SolverTermination::kMaxIterations: return "max_iterations";
    case SolverTermination::kTooFewPoints: return "too_few_points";
    case SolverTermination::kNoAnchor: return "no_anchor";
    case SolverTermination::kBadInput: return "bad_input";
    case SolverTermination::kNonFinite: return "non_finite";
    case SolverTermination::kInvalidOptions: return "invalid_options";
  }
  return "?";
}

}  // namespace interceptor
