#include "sim/controller.h"

#include <algorithm>

#include "model/dynamics.h"
#include "model/reaction_model.h"
#include "sys/errors.h"

namespace basereact {

TrackingController::TrackingController(const mjModel* m, const ArmIndex& arm, TrackingGains gains,
                                       Compensator* compensator)
    : model_(m), arm_(arm), gains_(gains), compensator_(compensator) {
  if (!compensator_ && arm.compensated()) {
    throw InputError(
        "the model has devices, thrusters or a second arm: it needs a compensated "
        "strategy (base-actuators, balancing-arm)");
  }
  commanded_dofs_ = arm.dofs;
  commanded_dofs_.insert(commanded_dofs_.end(), arm.aux_dofs.begin(), arm.aux_dofs.end());
  free_dofs_ = arm.support_dofs;  // station base: the structure the base hangs from
  if (arm.floating) {
    for (int k = 0; k < 6; ++k) free_dofs_.push_back(arm.free_dof + k);
  }
}

std::string TrackingController::TakeSaturation() {
  std::string s;
  s.swap(saturation_);
  return s;
}

double TrackingController::Clip(int a, double u) {
  if (!model_->actuator_ctrllimited[a]) return u;
  double lo = model_->actuator_ctrlrange[2 * a], hi = model_->actuator_ctrlrange[2 * a + 1];
  if (u >= lo && u <= hi) return u;
  if (saturation_.empty())
    saturation_ = ObjectName(model_, mjOBJ_ACTUATOR, a) + " at its ctrlrange";
  return std::clamp(u, lo, hi);
}

void TrackingController::Compute(const mjData* d, const JointPlan& plan, mjtNum* ctrl,
                                 const Eigen::VectorXd* qdd_correction) {
  // reference and feedback
  plan.Evaluate(d->time, &q_ref_, &qd_ref_, &qdd_ref_);
  qdd_cmd_.resize(arm_.n());
  for (int i = 0; i < arm_.n(); ++i) {
    double e = q_ref_(i) - d->qpos[arm_.qpos[i]];
    double ed = qd_ref_(i) - d->qvel[arm_.dofs[i]];
    qdd_cmd_(i) = qdd_ref_(i) + gains_.kd * ed + gains_.kp * e;
  }
  if (qdd_correction) qdd_cmd_ -= *qdd_correction;
  if (compensator_) {
    ComputeCompensated(d, qdd_cmd_, ctrl);
    return;
  }

  // inverse dynamics at the current state: d's own M, bias and passive forces (the position
  // and velocity stages have run)
  Eigen::VectorXd tau = ArmInverseDynamics(model_, d, arm_, qdd_cmd_);
  for (int i = 0; i < arm_.n(); ++i) ctrl[arm_.actuators[i]] = tau(i);
}

void TrackingController::ComputeCompensated(const mjData* d, const Eigen::VectorXd& qdd_cmd,
                                            mjtNum* ctrl) {
  const mjModel* m = model_;
  // the compensator's accelerations and thrusts
  compensator_->Command(d->qpos, d->qvel, qdd_cmd, &command_);
  if (!command_.limit.empty() && saturation_.empty()) saturation_ = command_.limit;

  const mjData* s = d;  // positions, M, bias and passive forces of the current state

  // thrusts, and the generalized forces they put on the free base: J' [f; t]
  Eigen::VectorXd f_free = Eigen::VectorXd::Zero(free_dofs_.size());
  RowMatrix jacp(3, m->nv), jacr(3, m->nv);
  for (size_t k = 0; k < arm_.thrusters.size(); ++k) {
    const int a = arm_.thrusters[k], site = m->actuator_trnid[2 * a];
    double u = Clip(a, command_.thrust(k));
    ctrl[a] = u;
    if (free_dofs_.empty()) continue;
    Eigen::Vector3d f, t;
    ThrusterUnitWrench(m, s, a, &f, &t);
    mj_jacSite(m, s, jacp.data(), jacr.data(), site);
    for (size_t i = 0; i < free_dofs_.size(); ++i) {
      f_free(i) += u * (jacp.col(free_dofs_[i]).dot(f) + jacr.col(free_dofs_[i]).dot(t));
    }
  }

  // one inverse dynamics over arm + auxiliary joints
  Eigen::VectorXd qdd(commanded_dofs_.size());
  qdd << qdd_cmd, command_.qdd_aux;
  Eigen::VectorXd tau = InverseDynamicsWithFreeDofs(m, s, commanded_dofs_, qdd, free_dofs_, f_free);
  for (int i = 0; i < arm_.n(); ++i) ctrl[arm_.actuators[i]] = Clip(arm_.actuators[i], tau(i));
  for (int i = 0; i < arm_.n_aux(); ++i) {
    ctrl[arm_.aux_actuators[i]] = Clip(arm_.aux_actuators[i], tau(arm_.n() + i));
  }
}

}  // namespace basereact
