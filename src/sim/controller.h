// Joint tracking controller: computed torque from MuJoCo's inverse dynamics plus PD feedback,
//   tau = ID(q, qd, qdd_ref + kd (qd_ref - qd) + kp (q_ref - q)),
// where ID accounts for the base acceleration of a floating base (dynamics.h). It runs inside
// MuJoCo's control callback, so under RK4 the torque is recomputed at every stage.
//
// With a compensator (compensator.h) the same callback also drives the auxiliary joints and
// thrusters: the compensator turns the arm's commanded accelerations into theirs, and one
// inverse dynamics over arm + auxiliary joints (the base free under the thrusts) gives every
// motor torque. Commands beyond an actuator's ctrlrange are clipped and reported as saturation.
#ifndef BASEREACT_SIM_CONTROLLER_H_
#define BASEREACT_SIM_CONTROLLER_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/arm.h"
#include "model/compensator.h"
#include "model/joint_plan.h"
#include "model/model.h"

namespace basereact {

struct TrackingGains {
  double kp = 1600;  // 1/s^2
  double kd = 80;    // 1/s
};

class TrackingController {
 public:
  // `compensator` may be null (the arm alone; the model then has no auxiliary joints or
  // thrusters); it must outlive the controller.
  TrackingController(const mjModel* m, const ArmIndex& arm, TrackingGains gains,
                     Compensator* compensator = nullptr);

  // Motor commands into ctrl (nu) for the state in `d` tracking `plan` at d->time. `d` must have
  // MuJoCo's position and velocity stages computed for its state (as inside mjcb_control, or
  // after mj_forward): its mass matrix, bias and passive forces are used as they are.
  // \param[in] qdd_correction  subtracted from the arm's commanded accelerations (dim n; null:
  //   none): a disturbance observer's estimate (sim/joint_servo.h)
  void Compute(const mjData* d, const JointPlan& plan, mjtNum* ctrl,
               const Eigen::VectorXd* qdd_correction = nullptr);

  // The last Compute's reference rates and the arm's commanded accelerations (dim n).
  const Eigen::VectorXd& qd_ref() const { return qd_ref_; }
  const Eigen::VectorXd& qdd_cmd() const { return qdd_cmd_; }

  // The saturation reported since the last call (empty if none): a device limit acted or a
  // command was clipped to its ctrlrange. Clears it.
  std::string TakeSaturation();

 private:
  void ComputeCompensated(const mjData* d, const Eigen::VectorXd& qdd_cmd, mjtNum* ctrl);
  double Clip(int actuator, double u);

  const mjModel* model_;
  const ArmIndex& arm_;
  TrackingGains gains_;
  Compensator* compensator_;
  Eigen::VectorXd q_ref_, qd_ref_, qdd_ref_, qdd_cmd_;
  std::vector<int> commanded_dofs_, free_dofs_;
  CompensatorCommand command_;
  std::string saturation_;
};

}  // namespace basereact

#endif  // BASEREACT_SIM_CONTROLLER_H_
