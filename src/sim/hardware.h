// The hardware between the truth and the nominal world (realism/realism.h), for one run: the
// sensors, the thruster valves, the motors' torque-speed envelope, and the digital controller's
// sample and hold. The run loop (sim/runner.h) owns one when the run is not ideal.
//
// Per control tick k, in the run loop's order:
//   SenseState   the encoders and the navigation solution at t_k (what the planner sees);
//   Command      digital control: the controller on the nominal model at the sensed state, its
//                command through the valves and the envelope into the truth's ctrl, held over
//                the tick (continuous control instead calls ContinuousCommand at every stage);
//   SenseReaction  the force/torque sensor's reading of the true base reaction at t_k (what the
//                compensator's feedback and the log's sensed_* columns get);
//   TakeSaturation what the hardware limited since the last call.
#ifndef BASEREACT_SIM_HARDWARE_H_
#define BASEREACT_SIM_HARDWARE_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "model/arm.h"
#include "model/joint_plan.h"
#include "model/model.h"
#include "model/reaction.h"
#include "realism/realism.h"
#include "realism/sensors.h"
#include "sim/controller.h"
#include "sim/joint_servo.h"
#include "sim/nav_filter.h"

namespace basereact {

class Hardware {
 public:
  // \param[in] truth, truth_arm  the simulated model and its index
  // \param[in] nominal, nominal_arm  the model the controller computes with (the same joints
  //   and actuators; the truth may order its actuators differently: realism/actuation.h)
  // \param[in] realism  the run's settings (not ideal); all must outlive this object
  // \param[in] dt  the control tick (s)
  // \param[in] gains  the tracking law's gains (the joint servo's bandwidths derive from them)
  Hardware(const mjModel* truth, const ArmIndex& truth_arm, const mjModel* nominal,
           const ArmIndex& nominal_arm, const RealismSettings& realism, double dt,
           const TrackingGains& gains);

  bool digital() const { return realism_.control == ControlMode::kDigital; }

  // Senses the true state in `d` (qpos, qvel of the truth model's layout). The station and its
  // rack (a station base's support joints) are not sensed: the sensed state has them at rest at
  // their pose of the first tick, as a flight arm's controller takes its mount. With the joint
  // servo (joint_control = "friction-compensated") the arm's rates are its filtered estimate, and
  // with nav.filter = "complementary" the floating base's pose the navigation filter's: what the
  // law feeds back and what a replanning starts from.
  void SenseState(const mjData* d);
  const Eigen::VectorXd& sensed_qpos() const { return qpos_; }
  const Eigen::VectorXd& sensed_qvel() const { return servo_ ? servo_qvel_ : qvel_; }

  // Digital control: the controller's command at the sensed state (SenseState first) at time t,
  // written to ctrl (nu of the truth) through the valves and the torque-speed envelope at the
  // true speeds in `d`. With joint_control = "friction-compensated" the law runs on the joint
  // servo's rate estimate, with its observer's correction and its friction feed-forward.
  void Command(const mjData* d, TrackingController* controller, const JointPlan& plan,
               mjtNum* ctrl);

  // Continuous control: the controller's command at the true state in `d` (an integration
  // stage), on the nominal model, through the torque-speed envelope.
  void ContinuousCommand(const mjData* d, TrackingController* controller, const JointPlan& plan,
                         mjtNum* ctrl);

  // The sensed base reaction for the true one at this tick.
  Wrench SenseReaction(const Wrench& truth);

  // What limited the hardware since the last call: the envelope, or an actuator at its force
  // limit in `d` (after mj_forward); empty if nothing. Clears it.
  std::string TakeSaturation(const mjData* d);

  // The friction-compensated joint servo (null under joint_control = "computed-torque").
  const JointServo* servo() const { return servo_ ? &*servo_ : nullptr; }

 private:
  void CommandAt(const mjData* d, const double* qpos, const double* qvel,
                 TrackingController* controller, const JointPlan& plan, mjtNum* ctrl);
  void Nominal(const mjData* d, const double* qpos, const double* qvel);
  void HoldSupportAtRest(const mjData* d);
  void ToTruth(mjtNum* ctrl) const;
  void Envelope(const mjData* d, mjtNum* ctrl);
  void Valves(mjtNum* ctrl);

  const mjModel* truth_;
  const ArmIndex& arm_;
  const mjModel* nominal_;
  const RealismSettings& realism_;
  DataPtr nominal_data_;
  StateSensor state_sensor_;
  ForceTorqueSensor ft_;
  std::optional<ThrusterValves> valves_;
  std::optional<JointServo> servo_;
  std::optional<NavigationFilter> nav_filter_;
  Eigen::VectorXd servo_qvel_;         // the sensed rates with the servo's estimate for the arm's
  std::vector<int> support_qpos_adr_;  // the support joints' qpos addresses
  std::vector<double> support_qpos_;   // their values at the first tick
  std::vector<int> to_truth_;          // per nominal actuator: the truth's actuator
  std::vector<const MotorSettings*> motor_classes_;  // per truth actuator (realism/actuation.h)
  bool speed_limited_ = false;                       // some motor has a no-load speed
  Eigen::VectorXd qpos_, qvel_, demand_, nominal_ctrl_;
  std::string saturation_;
};

}  // namespace basereact

#endif  // BASEREACT_SIM_HARDWARE_H_
