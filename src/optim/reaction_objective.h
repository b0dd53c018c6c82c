// The objective the optimizing planners share: a kinematic rollout of a candidate motion and the
// base reaction along it.
//
// Over a grid of coarse ticks t_k = t0 + k dt, k = 0..ticks (t_ticks = t_end), a planner's law
// gives at each tick the arm accelerations (n), its redundant joints' accelerations (n_r) and,
// optionally, an offset of the reference per task row. The sensors' wrench (F, M) there is
// ReactionAt on the rollout's scratch data with the coupled base acceleration (the simulation's
// own pipeline), and
//   J = sum_k w_k dt (G_k + accel_weight |qdd_r,k|^2),   G = W_F |F|^2 + W_M |M|^2   (eq. 4),
// the trapezoid rule (w_0 = w_ticks = 1/2, else 1), equal to |r|^2 for the residuals
//   r_k = sqrt(w_k dt) [sqrt(W_F) F_k; sqrt(W_M) M_k; sqrt(accel_weight) qdd_r,k]   (6 + n_r each).
// With the joints' nominal friction f (PlannerSetup::joint_friction, realism only) and a friction
// weight w_f > 0 (s), J also has the friction term
//   sum_k w_k dt w_f W_M sum_j f_j^2 rho_j,   rho_j = |qdd_j| exp(-(qd_j / v_s)^2) / (sqrt(pi) v_s)
// (n residuals more per tick: sqrt(w_k dt w_f W_M rho_j) f_j). rho_j integrates to the number of
// times joint j's rate crosses zero (a Gaussian-smoothed delta of qd_j at the stiction speed v_s),
// so the term charges each reversal (and each start from rest) the squared moment of the friction
// torque that flips there, for w_f seconds: the servo's response time, while the flip reaches the
// base. A joint at rest costs nothing; the term is exactly zero when the nominal friction is
// (every ideal run).
// A candidate fails (J = kFailedEvaluation, every residual sqrt(kFailedEvaluation / size)) when
// the rollout leaves the (offset) reference by kLostPath or more in any task row, or its
// velocities or accelerations go non-finite, or the law throws. Evaluate never throws.
#ifndef BASEREACT_OPTIM_REACTION_OBJECTIVE_H_
#define BASEREACT_OPTIM_REACTION_OBJECTIVE_H_

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "model/planner.h"
#include "model/rollout.h"
#include "optim/failure.h"

namespace basereact {
namespace optim {

// Path error beyond which a candidate rollout counts as failed (m or rad).
constexpr double kLostPath = 0.01;

// The coarse ticks of one evaluation: `ticks` of dt from t0, the last knot at t_end.
struct RolloutGrid {
  double t0 = 0, t_end = 0, dt = 0;
  int ticks = 0;
};

// What a planner's law sets at one tick.
struct TickMotion {
  Eigen::VectorXd qdd_a;   // arm joint accelerations (n), rad/s^2
  Eigen::VectorXd qdd_r;   // of which the redundant joints' (n_r)
  Eigen::VectorXd offset;  // reference offset per task row (m or rad); empty: none
};

// The law at tick k (point p, k = 0..ticks; k = ticks is the end knot).
using TickLaw = std::function<void(const RolloutPoint& p, int k, TickMotion* motion)>;

// One evaluation's state at every knot k = 0..ticks, recorded so that an evaluation whose law
// equals it before knot k can continue from there (EvaluateFrom) instead of rolling out again.
struct RolloutCheckpoints {
  Eigen::MatrixXd qpos, qvel;  // column k: the rollout state at knot k (nq, nv x ticks + 1)
  Eigen::VectorXd cost, g;     // the sums of the J and G terms of the knots before k (ticks + 1)
};

class ReactionObjective {
 public:
  // \param[in] setup the planner's setup (kept by reference: weights, model, arm, task).
  // \param[in] rollout the planner's rollout (its scratch data is overwritten).
  // \param[in] redundant number of redundant joints n_r.
  // \param[in] accel_weight weight of |qdd_r|^2 (N^2 s^4 / rad^2).
  // \param[in] friction_weight w_f of the friction term (s; 0: none).
  ReactionObjective(const PlannerSetup& setup, KinematicRollout* rollout, int redundant,
                    double accel_weight, double friction_weight = 0);

  // Residuals per tick (6 + n_r, + n with the friction term) and in all for `grid`.
  int per_tick() const { return 6 + redundant_ + static_cast<int>(friction_.size()); }
  int ResidualSize(const RolloutGrid& grid) const { return per_tick() * (grid.ticks + 1); }

  // J for the motion `law` from (qpos, qvel) at grid.t0 (N^2 s); `residuals` (when not null)
  // receives r, `g_integral` (when not null) the integral of G alone. Never throws.
  // With `record` (not null) it receives the evaluation's state at every knot.
  double Evaluate(const RolloutGrid& grid, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
                  const TickLaw& law, Eigen::VectorXd* residuals, double* g_integral = nullptr,
                  RolloutCheckpoints* record = nullptr);

  // J as Evaluate gives it for a law that equals the recorded evaluation's before knot `from`
  // (0..grid.ticks): the rollout continues from the recorded state there, on the same knot times,
  // so the result is bit-identical to a whole evaluation of `law`, for the ticks - from + 1 knots'
  // work. `residuals` (when not null) must hold the recorded evaluation's residuals on entry
  // (size ResidualSize(grid)); the rows of the knots from `from` on are overwritten. Never throws.
  double EvaluateFrom(const RolloutGrid& grid, const RolloutCheckpoints& recorded, int from,
                      const TickLaw& law, Eigen::VectorXd* residuals, double* g_integral = nullptr);

  // G (N^2) at the rollout's last evaluated point (its scratch data) for arm accelerations
  // qdd_a (n) with the base coupling of `point`.
  double ReactionCostAt(const RolloutPoint& point, const Eigen::VectorXd& qdd_a) const;

 private:
  // Adds tick k's terms (trapezoid weight `weight`); false when the candidate failed.
  bool AddTick(const RolloutPoint& p, int k, double weight, double dt, const TickMotion& motion,
               Eigen::VectorXd* residuals);
  // The friction term at tick k (the rollout's arm rates in p): its sum over the joints, and its
  // residuals, scaled by s, into `residuals` when not null.
  double AddFriction(const RolloutPoint& p, const Eigen::VectorXd& qdd_a, int k, double s,
                     Eigen::VectorXd* residuals) const;
  // The rollout from knot `from` at state (qpos, qvel) with the sums cost_, g_ of the knots
  // before it set; records the knots in `record` when not null. J, or kFailedEvaluation.
  double RollOut(const RolloutGrid& grid, int from, Eigen::VectorXd qpos, Eigen::VectorXd qvel,
                 const TickLaw& law, Eigen::VectorXd* residuals, double* g_integral,
                 RolloutCheckpoints* record);

  const PlannerSetup& setup_;
  KinematicRollout* rollout_;
  std::vector<int> task_rows_;
  int redundant_ = 0;
  double accel_weight_ = 0;
  double sf_ = 1, sm_ = 1, sa_ = 0;  // square roots of the weights
  // the friction term: sqrt(w_f W_M) f per arm joint (empty: none), 1 / v_s
  Eigen::VectorXd friction_;
  double inv_stiction_speed_ = 0;
  double cost_ = 0, g_ = 0;  // sums of the evaluation in progress
};

}  // namespace optim
}  // namespace basereact

#endif  // BASEREACT_OPTIM_REACTION_OBJECTIVE_H_
