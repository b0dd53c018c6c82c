// Planner `unoptimized`: the paper's non-optimal comparison (Sec. V.A.1). The redundant joints'
// Ritz coefficients are held constant, at the zero of a start from rest: the held joints stay
// still, and the remaining (non-redundant) joints solve the path exactly,
//   qdd_n = A_n^-1 (xdd_cmd - h),   qdd_held = 0,
// with A_n the square task model on the non-redundant joints. Which joints are held is the
// setting `held` (1-based joint numbers); empty chooses automatically: every candidate set is
// rolled out over the whole maneuver and the one whose smallest singular value of A_n stays
// largest (farthest from a singularity) wins.
#ifndef BASEREACT_PLANNERS_UNOPTIMIZED_UNOPTIMIZED_H_
#define BASEREACT_PLANNERS_UNOPTIMIZED_UNOPTIMIZED_H_

#include <Eigen/LU>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/planner.h"
#include "model/rollout.h"
#include "model/sigma_min.h"
#include "settings/settings.h"

namespace basereact {

struct UnoptimizedSettings {
  std::vector<int> held;  // 1-based joint numbers; empty = automatic choice

  static const SettingsDeclaration<UnoptimizedSettings>& Declaration();
};

class UnoptimizedPlanner : public Planner {
 public:
  explicit UnoptimizedPlanner(UnoptimizedSettings settings) : settings_(std::move(settings)) {}

  void Reset(const PlannerSetup& setup) override;
  void Plan(const PlannerState& state, JointPlan* plan) override;
  std::vector<std::string> DiagnosticNames() const override;
  void Diagnostics(double t, std::vector<double>* values) const override;
  std::vector<std::pair<std::string, std::string>> Info() const override;

  // Held joints in use (0-based), after Reset.
  const std::vector<int>& held() const { return held_; }

 private:
  // Accelerations with `solving` solving the path; *An = A_n, the task matrix's columns `solving`.
  Eigen::VectorXd Law(const RolloutPoint& point, const std::vector<int>& solving,
                      Eigen::MatrixXd* An);
  // Smallest singular value of A_n over a rollout of the whole maneuver with `held` still
  // (-1 when the rollout fails or leaves the path by more than 1 cm).
  double Score(const std::vector<int>& held);

  UnoptimizedSettings settings_;
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
  std::vector<int> held_, solving_;
  std::string choice_;
  KnotSeries sigma_min_;                     // smallest singular value of A_n, per knot
  Eigen::MatrixXd an_;                       // A_n of the last law call (scratch)
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;  // Law's buffers
  Eigen::VectorXd rhs_, qdd_n_;
  SigmaMinTracker sigma_tracker_;  // the diagnostic's sigma_min, tick by tick
  ExactMinimum score_min_;         // Score's minimum over the maneuver
};

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_UNOPTIMIZED_UNOPTIMIZED_H_
