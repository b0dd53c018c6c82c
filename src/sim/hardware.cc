#include "sim/hardware.h"

#include <cmath>

#include "model/dynamics.h"
#include "realism/actuation.h"

namespace basereact {
namespace {

// Each thruster channel's thrust when open: the setting, or its ctrlrange's upper bound.
std::vector<double> FullThrusts(const mjModel* m, const ArmIndex& arm, const ThrusterSettings& t) {
  std::vector<double> full;
  for (int a : arm.thrusters) {
    full.push_back(t.full_thrust > 0 ? t.full_thrust : m->actuator_ctrlrange[2 * a + 1]);
  }
  return full;
}

}  // namespace

Hardware::Hardware(const mjModel* truth, const ArmIndex& truth_arm, const mjModel* nominal,
                   const ArmIndex& nominal_arm, const RealismSettings& realism, double dt,
                   const TrackingGains& gains)
    : truth_(truth),
      arm_(truth_arm),
      nominal_(nominal),
      realism_(realism),
      nominal_data_(MakeData(nominal)),
      state_sensor_(truth, realism.encoder, realism.nav, static_cast<std::uint64_t>(realism.seed)),
      ft_(realism.ft, dt, static_cast<std::uint64_t>(realism.seed)) {
  if (realism.thruster.min_impulse_ns > 0 && !arm_.thrusters.empty()) {
    valves_.emplace(realism.thruster, FullThrusts(truth, arm_, realism.thruster), dt);
  }
  demand_.resize(static_cast<int>(arm_.thrusters.size()));
  nominal_ctrl_ = Eigen::VectorXd::Zero(nominal->nu);
  to_truth_.assign(nominal->nu, -1);
  auto map = [&](const std::vector<int>& from, const std::vector<int>& to) {
    for (size_t i = 0; i < from.size(); ++i) to_truth_[from[i]] = to[i];
  };
  map(nominal_arm.actuators, truth_arm.actuators);
  map(nominal_arm.aux_actuators, truth_arm.aux_actuators);
  map(nominal_arm.thrusters, truth_arm.thrusters);
  motor_classes_ = MotorClasses(truth, truth_arm, realism);
  for (const MotorSettings* c : motor_classes_)
    speed_limited_ = speed_limited_ || (c && c->max_speed > 0);
  for (int j : truth_arm.support_joints) {
    const int n = truth->jnt_type[j] == mjJNT_FREE ? 7 : 1;
    for (int k = 0; k < n; ++k) support_qpos_adr_.push_back(truth->jnt_qposadr[j] + k);
  }
  if (realism.nav.filter == "complementary" && truth_arm.floating) {
    nav_filter_.emplace(truth_arm, realism.nav, dt, static_cast<std::uint64_t>(realism.seed));
  }
  if (realism.joint_control == JointControl::kFrictionCompensated) {
    servo_.emplace(
        nominal, nominal_arm, NominalArmJoints(nominal, nominal_arm, realism), realism.servo,
        DeriveServoBandwidths(gains, realism.servo, realism.arm_motor.time_constant_s, dt), dt);
  }
}

// The motors' torque-speed envelope at the true speeds in `d`.
void Hardware::Envelope(const mjData* d, mjtNum* ctrl) {
  if (!speed_limited_) return;
  std::string limited = LimitBySpeed(truth_, motor_classes_, d, ctrl);
  if (saturation_.empty()) saturation_ = limited;
}

// The controller's command (nominal actuator order) into the truth's ctrl.
void Hardware::ToTruth(mjtNum* ctrl) const {
  for (int a = 0; a < nominal_->nu; ++a) {
    if (to_truth_[a] >= 0) ctrl[to_truth_[a]] = nominal_ctrl_(a);
  }
}

// The structure the base hangs from (the station and its rack: ArmIndex::support_joints) carries
// none of the arm's sensors: the sensed state has it at rest where it was at the first tick.
void Hardware::HoldSupportAtRest(const mjData* d) {
  if (support_qpos_.empty()) {
    for (int a : support_qpos_adr_) support_qpos_.push_back(d->qpos[a]);
  }
  for (size_t i = 0; i < support_qpos_adr_.size(); ++i)
    qpos_(support_qpos_adr_[i]) = support_qpos_[i];
  for (int v : arm_.support_dofs) qvel_(v) = 0;
}

void Hardware::SenseState(const mjData* d) {
  state_sensor_.Sense(d, &qpos_, &qvel_);
  if (!arm_.support_joints.empty()) HoldSupportAtRest(d);
  if (nav_filter_) nav_filter_->Update(d->qpos, qvel_, &qpos_);
  if (servo_) {
    servo_qvel_ = qvel_;
    servo_->Estimate(arm_, qpos_.data(), servo_qvel_.data());
  }
}

// The nominal model's data at the state (qpos, qvel) and time of `d`, position and velocity
// stages computed (what the controller's inverse dynamics needs).
void Hardware::Nominal(const mjData* d, const double* qpos, const double* qvel) {
  mjData* nd = nominal_data_.get();
  nd->time = d->time;
  mju_copy(nd->qpos, qpos, nominal_->nq);
  mju_copy(nd->qvel, qvel, nominal_->nv);
  ComputePosVel(nominal_, nd, /*with_inertia=*/true);
}

void Hardware::Command(const mjData* d, TrackingController* controller, const JointPlan& plan,
                       mjtNum* ctrl) {
  CommandAt(d, qpos_.data(), sensed_qvel().data(), controller, plan, ctrl);
}

void Hardware::ContinuousCommand(const mjData* d, TrackingController* controller,
                                 const JointPlan& plan, mjtNum* ctrl) {
  CommandAt(d, d->qpos, d->qvel, controller, plan, ctrl);
}

// The controller on the nominal model at (qpos, qvel), then the truth's hardware: its actuator
// order, the valves (digital control only: the settings' rule), the torque-speed envelope.
void Hardware::CommandAt(const mjData* d, const double* qpos, const double* qvel,
                         TrackingController* controller, const JointPlan& plan, mjtNum* ctrl) {
  Nominal(d, qpos, qvel);
  controller->Compute(nominal_data_.get(), plan, nominal_ctrl_.data(),
                      servo_ ? &servo_->correction() : nullptr);
  if (servo_) {
    servo_->AddFeedForward(controller->qd_ref(), controller->qdd_cmd(), nominal_ctrl_.data());
  }
  ToTruth(ctrl);
  Valves(ctrl);
  Envelope(d, ctrl);
}

// The thrusters' demanded thrusts through the on/off valves.
void Hardware::Valves(mjtNum* ctrl) {
  if (!valves_) return;
  const int nt = static_cast<int>(arm_.thrusters.size());
  for (int i = 0; i < nt; ++i) demand_(i) = ctrl[arm_.thrusters[i]];
  Eigen::VectorXd thrust = valves_->Apply(demand_);
  for (int i = 0; i < nt; ++i) ctrl[arm_.thrusters[i]] = thrust(i);
}

Wrench Hardware::SenseReaction(const Wrench& truth) { return ft_.Sample(truth); }

std::string Hardware::TakeSaturation(const mjData* d) {
  std::string s;
  s.swap(saturation_);
  if (!s.empty()) return s;
  for (int a = 0; a < truth_->nu; ++a) {
    if (!truth_->actuator_forcelimited[a]) continue;
    const double lo = truth_->actuator_forcerange[2 * a],
                 hi = truth_->actuator_forcerange[2 * a + 1];
    const double f = d->actuator_force[a];
    if (f <= lo || f >= hi) return ObjectName(truth_, mjOBJ_ACTUATOR, a) + " at its force limit";
  }
  return s;
}

}  // namespace basereact
