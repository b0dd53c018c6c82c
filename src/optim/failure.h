// The one failure policy of the optimization layer.
//
// An evaluation that cannot be completed (the rollout left the path, went non-finite, or threw)
// is worth kFailedEvaluation: large and finite, so that no optimizer breaks on it, and far above
// any cost a motion along the path has (N^2 s or N^2 for the reaction costs). Objectives clamp
// their value to it; every consumer tests Failed(f). Nothing throws into an optimizer.
#ifndef BASEREACT_OPTIM_FAILURE_H_
#define BASEREACT_OPTIM_FAILURE_H_

namespace basereact {
namespace optim {

// Objective value of a failed evaluation.
constexpr double kFailedEvaluation = 1e12;

// True for a failed (or non-finite) objective value.
inline bool Failed(double f) { return !(f < kFailedEvaluation); }

// f, or kFailedEvaluation when f is non-finite or above it.
inline double Clamped(double f) { return Failed(f) ? kFailedEvaluation : f; }

}  // namespace optim
}  // namespace basereact

#endif  // BASEREACT_OPTIM_FAILURE_H_
