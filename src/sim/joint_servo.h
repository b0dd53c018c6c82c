// The arm's joint servo for real joints (realism.joint_control = "friction-compensated",
// docs/realism.md "Joint control"): what a flight manipulator's joint controller adds to the
// computed-torque law of sim/controller.h, once per digital control tick.
//
//  1. Rate estimate. The encoders' angles, differenced over the tick and low-passed at w_f,
//     replace the rate sensor's reading in the law's feedback (a 100:1 geared 17-bit encoder's
//     angle is ~6x less noisy per tick than its rate output).
//  2. Friction feed-forward from the nominal joints (realism/actuation.h: NominalArmJoints),
//     on the reference rate, so it switches ahead of a reversal and does not chatter on noise:
//       tau_ff = f tanh(qd_ref / v_s) + (c - c_model) qd_ref,
//     f, c the nominal Coulomb and viscous friction, c_model the damping the nominal model's
//     inverse dynamics already has (model-based friction compensation on the desired velocity:
//     Armstrong-Helouvry, Dupont and Canudas de Wit, Automatica 30(7), 1994, sec. 5; Bona and
//     Indri, ICRA 2005).
//  3. A disturbance observer on each joint's acceleration (Ohnishi, Shibata and Murakami, IEEE/ASME
//     Trans. Mechatronics 1(1), 1996): what the joint did against what the law commanded,
//       a_dist = Q(s) [s v - L(s) u],   Q = w_o / (s + w_o),  L = 1 / (tau_m s + 1),
//     (v the rate estimate, u the acceleration the law asked of the inverse dynamics, L the
//     nominal motor lag, both through the same rate filter), subtracted from the next tick's
//     commanded acceleration: friction the feed-forward missed, stiction, and the rigid-body
//     knowledge errors, up to w_o.
// Bandwidths (0 in [realism.servo] = derived): the PD's natural frequency w_n = sqrt(kp);
// w_f = 5 w_n (11 degrees of phase at w_n); w_o = min(2 w_n, 1 / (4 T)), T = tau_m + 1.5 dt the
// loop's delay (the motor's lag, the sample-and-hold's half tick and the sensing's tick), which
// keeps the observer loop's delay phase w_o T below 15 degrees (Sariyildiz and Ohnishi, IEEE Trans.
// Ind. Electron. 62(1), 2015, on the DOB's bandwidth against delay and noise).
#ifndef BASEREACT_SIM_JOINT_SERVO_H_
#define BASEREACT_SIM_JOINT_SERVO_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

#include "model/arm.h"
#include "realism/actuation.h"
#include "realism/realism.h"
#include "sim/controller.h"

namespace basereact {

// The servo's bandwidths as used (rad/s).
struct ServoBandwidths {
  double natural = 0;   // w_n of the PD (ServoTrackingGains's)
  double rate = 0;      // w_f
  double observer = 0;  // w_o
};

// The tracking gains the friction-compensated servo runs with: `gains`, or where their natural
// frequency sqrt(kp) exceeds 1 / (4 (tau_m + 1.5 dt)) (the bound on the observer's bandwidth:
// the loop's delay then costs at most a quarter radian of phase there) that frequency, the
// damping ratio kept. The paper arms (tau_m 1.4 ms, dt 1 ms: 86 rad/s) keep theirs (40 rad/s).
// \param[in] gains  the scenario's [control] gains
// \param[in] tau_m  the motors' nominal lag (s)
// \param[in] dt     the control tick (s)
TrackingGains ServoTrackingGains(const TrackingGains& gains, double tau_m, double dt);

// \param[in] gains   the tracking law's gains
// \param[in] servo   the settings (0 = derived)
// \param[in] tau_m   the motors' nominal lag (s)
// \param[in] dt      the control tick (s)
// \return the bandwidths the servo uses
ServoBandwidths DeriveServoBandwidths(const TrackingGains& gains, const ServoSettings& servo,
                                      double tau_m, double dt);

class JointServo {
 public:
  // \param[in] nominal      the model the law computes with (its dofs' damping: c_model)
  // \param[in] nominal_arm  its index (arm joints' dofs and actuators)
  // \param[in] joints       the nominal joints (dim nominal_arm.n())
  // \param[in] settings     [realism.servo]
  // \param[in] bandwidths   DeriveServoBandwidths's
  // \param[in] dt           the control tick (s)
  JointServo(const mjModel* nominal, const ArmIndex& nominal_arm, std::vector<NominalJoint> joints,
             const ServoSettings& settings, const ServoBandwidths& bandwidths, double dt);

  // Step 1 and the observer's update, once per tick at the sensed state: replaces the arm joints'
  // rates in `qvel` (the truth's layout, `truth_arm`'s dofs) with the estimate.
  // \param[in] truth_arm  the sensed state's index
  // \param[in] qpos       the sensed positions (dim truth nq)
  // \param[in,out] qvel   the sensed rates (dim truth nv): the arm's replaced
  void Estimate(const ArmIndex& truth_arm, const double* qpos, double* qvel);

  // The observer's estimate to subtract from the law's commanded acceleration (dim n).
  const Eigen::VectorXd& correction() const { return a_dist_; }

  // Step 2 into the law's command (nominal actuator order), and the commanded acceleration the law
  // used this tick (its PD less the correction) for the observer's next update.
  // \param[in] qd_ref   the reference rates (dim n)
  // \param[in] qdd_cmd  the acceleration the law asked of the inverse dynamics (dim n)
  // \param[in,out] ctrl the nominal model's ctrl (dim nominal nu): the arm's torques get tau_ff,
  //                     then are clamped to the nominal limit (the amplifier's current limit)
  // While any arm torque is at its limit the observer holds its estimate (conditional
  // integration: the acceleration the limit withholds is not a disturbance to cancel).
  void AddFeedForward(const Eigen::VectorXd& qd_ref, const Eigen::VectorXd& qdd_cmd, double* ctrl);

  const std::vector<NominalJoint>& joints() const { return joints_; }
  const ServoBandwidths& bandwidths() const { return bandwidths_; }

 private:
  std::vector<int> actuators_;  // the arm's, nominal order
  std::vector<NominalJoint> joints_;
  ServoBandwidths bandwidths_;
  Eigen::VectorXd model_damping_;  // c_model per joint
  double v_s_, ff_fraction_;
  double alpha_rate_, alpha_observer_, alpha_motor_;  // 1 - exp(-w dt) of each filter
  double dt_;
  bool started_ = false;
  bool saturated_ = false;  // an arm torque was at its limit last tick
  Eigen::VectorXd q_prev_, v_, v_prev_, u_, u_motor_, u_filtered_, a_dist_;
};

}  // namespace basereact

#endif  // BASEREACT_SIM_JOINT_SERVO_H_
