#include "core/reaction_model.h"

namespace basereact {

Wrench ReactionModel::Predict(const Eigen::VectorXd& qdd_a) const {
  Eigen::Matrix<double, 6, 1> w = B * qdd_a + w0;
  Wrench out;
  out.force = w.head<3>();
  out.moment = w.tail<3>();
  return out;
}

Wrench ReactionAt(const mjModel* m, mjData* d, const ArmIndex& arm, const Eigen::VectorXd& qacc) {
  mju_copy(d->qacc, qacc.data(), m->nv);
  mj_sensorAcc(m, d);  // runs mj_rnePostConstraint for the force/torque sensors
  return MeasuredReaction(d, arm);
}

ReactionModel ComputeReactionModel(const mjModel* m, mjData* d, const ArmIndex& arm,
                                   const BaseCoupling& coupling) {
  // w0 at qdd_a = 0 (the base still accelerates by g on a floating base)
  ReactionModel out;
  out.B.resize(6, arm.n());
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.n());
  Eigen::VectorXd qacc = FullAcceleration(m, arm, coupling, zero);
  Wrench w0 = ReactionAt(m, d, arm, qacc);
  out.w0 << w0.force, w0.moment;

  // B column by column: the velocity terms cancel in the difference
  for (int i = 0; i < arm.n(); ++i) {
    Eigen::VectorXd unit = zero;
    unit(i) = 1;
    Wrench wi = ReactionAt(m, d, arm, FullAcceleration(m, arm, coupling, unit));
    out.B.col(i) << wi.force - w0.force, wi.moment - w0.moment;
  }
  return out;
}

}  // namespace basereact
