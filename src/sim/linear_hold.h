// The hold as the linear time-invariant system it is. After the maneuver the arm holds a fixed
// reference; with ideal hardware, no compensator, no contact, no active constraint and no
// gravity, the tick map of the run loop (forward pass with the controller's torques, then the
// integrator's step),
//   x_{k+1} = F(x_k),   x = (the joints' positions but free joints', velocities, actuator states),
// is smooth and time-invariant, and the hold's deviations from the state x_h it starts at are
// small (vibrations). LinearHold linearizes F at x_h by central differences of whole ticks,
//   F(x_h + e) = x_h + b + A e + O(|e|^2),   b = F(x_h) - x_h (exact: one tick),
// and the outputs likewise, y(x_h + e) = y_h + C e (y: the model's sensordata, then the measured
// base reaction's force and moment), and propagates e_{k+1} = b + A e_k at the simulation tick.
//
// A free joint's position is no state: without gravity and contacts the dynamics do not depend on
// a free body's pose (its orientation enters the world-frame outputs only, by a rotation of the
// order of the hold's drift). It is carried by integrating the free joint's velocity (trapezoid).
//
// Once every mode of A but the conserved ones (|lambda - 1| <= kRigidTolerance: the free bodies'
// momenta) has decayed below 1e-17 of its start (settle_ticks(); an undamped or growing mode never
// settles), e_k is affine in k to rounding, and Advance extrapolates it: the rest of the hold costs
// a vector addition per tick.
#ifndef BASEREACT_SIM_LINEAR_HOLD_H_
#define BASEREACT_SIM_LINEAR_HOLD_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace basereact {

// What the run loop does in one tick of the hold, on any mjData of its model.
struct HoldTickMap {
  // From d's state at d->time: the forward pass (with the controller's torques) and the step to
  // the next tick. Throws on a MuJoCo error.
  std::function<void(mjData* d)> step;
  // After a forward pass of d: the outputs into y (dim outputs).
  std::function<void(const mjData* d, double* y)> output;
  int outputs = 0;
  // A forward pass of d (with the controller's torques).
  std::function<void(mjData* d)> forward;
};

class LinearHold {
 public:
  // |lambda - 1| at most this: a conserved mode (a free body's momentum), never decaying.
  static constexpr double kRigidTolerance = 1e-6;

  // Linearizes the tick map at the state of `at` (its qpos, qvel, act and time) by forward
  // differences (nx + 1 ticks and forward passes); `scratch` is a mjData of the same model.
  // nullopt, with the reason, when a derivative is not finite. Its modes are not analysed yet:
  // settle_ticks() is -1 (never settles) until FindModes.
  static std::optional<LinearHold> Build(const mjModel* m, const mjData* at, const HoldTickMap& map,
                                         mjData* scratch, std::string* reason);
  // The modes of A: when the decaying ones settle (settle_ticks()). False, with the reason, when a
  // mode grows (|lambda| > 1 + kRigidTolerance): the model cannot stand for the simulation.
  bool FindModes(std::string* reason);

  int states() const { return static_cast<int>(e_.size()); }
  // Ticks after the start when every decaying mode is below 1e-17 of its start (-1: never).
  long settle_ticks() const { return settle_ticks_; }
  // The largest |lambda| of the modes that decay (the slowest one's per-tick factor).
  double slowest_decay() const { return slowest_decay_; }

  // One tick on: e <- b + A e, or, from settle_ticks() on, e <- e + (the settled increment).
  void Advance();
  // The outputs at the current tick: y_h + C e (dim outputs).
  const Eigen::VectorXd& outputs() const { return y_; }
  // The state at the current tick into d's qpos, qvel and act (free joints' positions
  // integrated from their velocities).
  void State(const mjModel* m, mjData* d) const;
  long ticks() const { return k_; }
  // How far the state is from where the model was made: |e|_inf (rad, m, rad/s, m/s).
  double deviation() const { return e_.lpNorm<Eigen::Infinity>(); }
  // Whether its decaying modes are settled (Advance extrapolates).
  bool settled() const { return settle_ticks_ >= 0 && k_ >= settle_ticks_; }

 private:
  LinearHold() = default;
  void Perturb(const mjModel* m, const Eigen::VectorXd& e, mjData* d) const;
  void Difference(const mjModel* m, const mjData* d, Eigen::VectorXd* e) const;
  void FindSettling();

  double dt_ = 0;
  int nv_ = 0, na_ = 0;
  std::vector<int> position_dofs_;  // the dofs whose positions are states (not free joints')
  std::vector<int> free_dofs_;      // the free joints' dofs (6 each)
  Eigen::VectorXd qpos_h_, qvel_h_, act_h_;  // x_h
  Eigen::MatrixXd A_, C_;
  Eigen::VectorXd b_, y_h_;
  long settle_ticks_ = -1;
  double slowest_decay_ = 0;
  // the propagation
  long k_ = 0;
  Eigen::VectorXd e_, next_, y_, de_, dy_;
  Eigen::VectorXd free_displacement_;  // the free joints' position change since x_h (tangent)
  Eigen::VectorXd free_velocity_;      // their velocity at the current tick
};

}  // namespace basereact

#endif  // BASEREACT_SIM_LINEAR_HOLD_H_
