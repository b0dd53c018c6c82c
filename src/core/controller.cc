#include "core/controller.h"

#include "core/dynamics.h"

namespace basereact {

TrackingController::TrackingController(const mjModel* m, const ArmIndex& arm, TrackingGains gains)
    : model_(m), arm_(arm), gains_(gains), scratch_(MakeData(m)) {}

void TrackingController::Compute(const mjData* d, const JointPlan& plan, mjtNum* ctrl) {
  // reference and feedback
  plan.Evaluate(d->time, &q_ref_, &qd_ref_, &qdd_ref_);
  Eigen::VectorXd qdd_cmd(arm_.n());
  for (int i = 0; i < arm_.n(); ++i) {
    double e = q_ref_(i) - d->qpos[arm_.qpos[i]];
    double ed = qd_ref_(i) - d->qvel[arm_.dofs[i]];
    qdd_cmd(i) = qdd_ref_(i) + gains_.kd * ed + gains_.kp * e;
  }

  // inverse dynamics at the current state, on scratch data
  mjData* s = scratch_.get();
  mju_copy(s->qpos, d->qpos, model_->nq);
  mju_copy(s->qvel, d->qvel, model_->nv);
  ComputePosVel(model_, s);
  Eigen::VectorXd tau = ArmInverseDynamics(model_, s, arm_, qdd_cmd);
  for (int i = 0; i < arm_.n(); ++i) ctrl[arm_.actuators[i]] = tau(i);
}

}  // namespace basereact
