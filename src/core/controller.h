// Joint tracking controller: computed torque from MuJoCo's inverse dynamics plus PD feedback,
//   tau = ID(q, qd, qdd_ref + kd (qd_ref - qd) + kp (q_ref - q)),
// where ID accounts for the base acceleration of a floating base (dynamics.h). It runs inside
// MuJoCo's control callback, so under RK4 the torque is recomputed at every stage.
#ifndef BASEREACT_CORE_CONTROLLER_H_
#define BASEREACT_CORE_CONTROLLER_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "core/arm.h"
#include "core/joint_plan.h"
#include "core/model.h"

namespace basereact {

struct TrackingGains {
  double kp = 1600;  // 1/s^2
  double kd = 80;    // 1/s
};

class TrackingController {
 public:
  TrackingController(const mjModel* m, const ArmIndex& arm, TrackingGains gains);

  // Motor commands (N m) into ctrl (nu) for the state in `d` tracking `plan` at d->time.
  void Compute(const mjData* d, const JointPlan& plan, mjtNum* ctrl);

 private:
  const mjModel* model_;
  const ArmIndex& arm_;
  TrackingGains gains_;
  DataPtr scratch_;
  Eigen::VectorXd q_ref_, qd_ref_, qdd_ref_;
};

}  // namespace basereact

#endif  // BASEREACT_CORE_CONTROLLER_H_
