#include "planners/pseudoinverse/pseudoinverse.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace basereact {

PseudoinverseSettings PseudoinverseSettings::Parse(Params& params) {
  PseudoinverseSettings s;
  s.null_damping = params.Number("null_damping", s.null_damping);
  if (s.null_damping < 0) params.Fail("null_damping", "must be >= 0");
  params.Finish();
  return s;
}

void PseudoinversePlanner::Reset(const PlannerSetup& setup) {
  setup_ = setup;
  rollout_ = std::make_unique<KinematicRollout>(setup_);
  free_ = FreeJoints(setup_);
  if (free_.size() < TaskRows(setup_.task).size()) {
    throw InputError("pseudoinverse: fewer free joints than task coordinates");
  }
}

Eigen::VectorXd PseudoinversePlanner::Law(const RolloutPoint& point) {
  // free columns of the task model
  const int nf = static_cast<int>(free_.size());
  Eigen::MatrixXd A(point.task.A.rows(), nf);
  Eigen::VectorXd qd(nf);
  for (int c = 0; c < nf; ++c) {
    A.col(c) = point.task.A.col(free_[c]);
    qd(c) = point.qd_a(free_[c]);
  }

  // minimum-norm acceleration plus self-motion damping
  Eigen::MatrixXd Ap = PseudoInverse(A);
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(nf, nf) - Ap * A;
  Eigen::VectorXd qdd_f = Ap * (point.xdd_cmd - point.task.h) - settings_.null_damping * (N * qd);
  sigma_min_.push_back(MinSingularValue(A));

  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(setup_.arm->n());
  for (int c = 0; c < nf; ++c) qdd(free_[c]) = qdd_f(c);
  return qdd;
}

void PseudoinversePlanner::Plan(const PlannerState& state, JointPlan* plan) {
  int ticks = TicksUntil(state.time, setup_.NextStepBoundary(state.time), setup_.sim_dt);
  plan->Reset(state.time, setup_.sim_dt, setup_.arm->n());
  plan_t0_ = state.time;
  sigma_min_.clear();
  Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
  rollout_->Run(state.time, ticks, [this](const RolloutPoint& p) { return Law(p); }, &qpos, &qvel,
                plan);
}

std::vector<std::string> PseudoinversePlanner::DiagnosticNames() const { return {"sigma_min"}; }

void PseudoinversePlanner::Diagnostics(double t, std::vector<double>* values) const {
  int k = static_cast<int>(std::floor((t - plan_t0_) / setup_.sim_dt + 1e-9));
  k = std::clamp<int>(k, 0, static_cast<int>(sigma_min_.size()) - 1);
  values->assign(1, sigma_min_.empty() ? 0.0 : sigma_min_[k]);
}

}  // namespace basereact
