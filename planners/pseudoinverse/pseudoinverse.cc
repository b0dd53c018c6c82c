#include "planners/pseudoinverse/pseudoinverse.h"

#include <algorithm>
#include <cmath>

#include "model/redundancy.h"
#include "sys/errors.h"

namespace basereact {

const SettingsDeclaration<PseudoinverseSettings>& PseudoinverseSettings::Declaration() {
  using S = PseudoinverseSettings;
  static const SettingsDeclaration<S> declaration =
      SettingsDeclaration<S>("pseudoinverse")
          .Number("null_damping", &S::null_damping, AtLeast(0), "1/s",
                  "damping of the self-motion velocity; 0 = the pure minimum-norm acceleration");
  return declaration;
}

void PseudoinversePlanner::Reset(const PlannerSetup& setup) {
  setup_ = setup;
  rollout_ = std::make_unique<KinematicRollout>(setup_);
  sigma_tracker_.Reset();
  free_ = FreeJoints(setup_);
  if (free_.size() < TaskRows(setup_.task).size()) {
    throw InputError("pseudoinverse: fewer free joints than task coordinates");
  }
}

Eigen::VectorXd MinimumNormAcceleration(const RolloutPoint& point, const std::vector<int>& free,
                                        double null_damping, double* sigma_min) {
  // free columns of the task model
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd A = Columns(point.task.A, free);
  Eigen::VectorXd qd(nf);
  for (int c = 0; c < nf; ++c) qd(c) = point.qd_a(free[c]);

  // minimum-norm acceleration plus self-motion damping
  Eigen::MatrixXd Ap = PseudoInverse(A);
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(nf, nf) - Ap * A;
  Eigen::VectorXd qdd_f = Ap * (point.xdd_cmd - point.task.h) - null_damping * (N * qd);
  if (sigma_min) *sigma_min = MinSingularValue(A);

  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(point.qd_a.size());
  for (int c = 0; c < nf; ++c) qdd(free[c]) = qdd_f(c);
  return qdd;
}

Eigen::VectorXd PseudoinversePlanner::Law(const RolloutPoint& point) {
  Eigen::VectorXd qdd = MinimumNormAcceleration(point, free_, settings_.null_damping, nullptr);
  // the diagnostic: JacobiSVD's sigma_min to rounding, warm-started from the previous tick
  sigma_min_.Push(sigma_tracker_.Compute(Columns(point.task.A, free_)));
  return qdd;
}

void PseudoinversePlanner::Plan(const PlannerState& state, JointPlan* plan) {
  sigma_min_.Reset(state.time, setup_.sim_dt);
  PlanToNextStep(
      setup_, rollout_.get(), state, [this](const RolloutPoint& p) { return Law(p); }, plan);
}

std::vector<std::string> PseudoinversePlanner::DiagnosticNames() const { return {"sigma_min"}; }

void PseudoinversePlanner::Diagnostics(double t, std::vector<double>* values) const {
  values->assign(1, sigma_min_.At(t));
}

}  // namespace basereact
