// Planner `horizon`: receding-horizon optimization of the redundant motion, beyond the paper. It
// sits between the paper's local method (Sec. IV.B: G minimized at the end of each step) and its
// global one (Sec. IV.A: the integral of G over the whole maneuver, Rayleigh-Ritz coefficients).
//
// Partition (eq. 11). The free joints split into non-redundant ones n (as many as task rows) and
// redundant ones r: the split whose A_n is best conditioned at the initial state (BestPartition),
// or the setting `redundant`. At every tick of every rollout the non-redundant joints solve the
// path exactly for whatever the redundant joints do:
//   qdd_n = A_n^-1 (xdd_cmd - h - A_r qdd_r).
//
// Decision variables. Over the horizon [t_i, t_h], t_h = min(T, t_i + horizon_steps * step)
// (horizon_steps = 0: t_h = T, the rest of the maneuver), each redundant joint's acceleration is
// piecewise linear in time through K = `knots` equally spaced control values, spacing
// h = (t_h - t_i) / (K - 1):
//   qdd_r(t_i + tau) = c_k + (c_{k+1} - c_k) (tau - k h) / h,   k h <= tau <= (k + 1) h.
// The redundant joints reach rest at t_h by construction: c_{K-1} = 0 (no acceleration left) and
//   integral qdd_r dt = h (c_0 / 2 + c_1 + ... + c_{K-2}) = -qd_r(t_i)   (velocity zero at t_h),
// with qd_r(t_i) the measured velocity. c_0 is free, or, with `continuous`, the acceleration the
// previous plan had for t_i (no jump at the replanning instants). The remaining free knots
// x = (c_f..c_{K-2}) are x = x_p + N z, N an orthonormal basis of the null space of the velocity
// condition and x_p its minimum-norm solution: the optimizer's variables are z, K - 2 (K - 3 when
// continuous) per redundant joint. With the path at rest at T and the redundant joints at rest,
// the non-redundant joints are at rest too.
//
// Cost. J(z) = integral_{t_i}^{t_h} (G + accel_weight |qdd_r|^2) dt, G = W_F |F|^2 + W_M |M|^2
// (eq. 4): the shared optim::ReactionObjective (src/optim/reaction_objective.h) on a kinematic
// rollout from the measured state at a coarse tick dt_c ~ step / eval_substeps (but at least 4
// ticks per knot interval, so that a short horizon's fine profile is resolved rather than
// exploited between ticks, and no finer than the simulation tick), with the wrench the sensors
// would measure at every tick, trapezoid rule. Within a tick the acceleration is the profile's
// mean over the tick, so any tick reproduces the profile's velocity change exactly. The small
// effort term tames what pure G invites on the 2-redundant arms (on example 5 the G optimum
// builds internal motion and stops it hard in the last steps): it lowers that peak acceleration
// and the floating-base simulation's RK4 momentum drift at a small change of the integral of G
// (docs/planners.md, "Measured notes on the optimizing planners").
//
// Search, warm-started from the previous solution resampled at the new knot times (the applied
// step shifted away) and projected onto the new velocity condition; cold, from the better of
// rest (z = 0) and the least-squares fit of the minimum-norm motion (the pseudoinverse
// baseline's law), which keeps a pinned partition whose A_n turns singular at rest usable; a
// warm start that fails from the new state (its rollout loses the path) searches cold too. The
// default `algorithm` "LM" is Levenberg-Marquardt (optim::LevenbergMarquardt) on the residuals
// whose squared norm is J, r_k = sqrt(w_k dt_c) [sqrt(W_F) F_k; sqrt(W_M) M_k;
// sqrt(accel_weight) qdd_r,k] (w_k the trapezoid weights), with the forward-difference Jacobian
// (n + 1 rollouts per iteration): J is a sum of squares of quantities nearly affine in z, so
// Gauss-Newton steps converge in a few iterations. It reaches the cost NLopt's LN_BOBYQA reaches
// with fewer rollouts, and with fewer than Eigen's MINPACK Levenberg-Marquardt
// (bench/least_squares_bench.cc; docs/planners.md, "Measured notes on the optimizing planners"),
// so it is the default; every NLopt algorithm of optim/nlopt_solver.h can be selected by name.
// After an accepted step the Jacobian is updated by Broyden's rank-one formula instead of
// evaluated again, `broyden_updates` steps in a row (one rollout per iteration instead of n + 1);
// a step of an updated Jacobian that does not lower J has it evaluated again (what that saves:
// docs/planning-cost.md, "horizon's Broyden updates"). Stops after `max_evals` cost
// evaluations (`first_max_evals` for the cold start), when a step lowers J by less than
// ftol_rel J, or moves z by less than xtol_rel |z|. Bounds |z_k| <= accel_bound. The outcome, as
// an NLopt result code for every algorithm, is the diagnostic `nlopt_status`; a failed search
// still applies the best profile it evaluated. Failed candidates cost optim::kFailedEvaluation
// (the layer's one policy), and the objective never throws.
//
// Apply. The first planner step is rolled out at the simulation tick into the JointPlan; the
// run loop calls again at the next step boundary with the measured state (receding horizon).
// After the maneuver (hold) the redundant joints decelerate uniformly to rest over one step.
//
// Floating base: the rollout's task model eliminates the base (path in the inertial frame) and
// ReactionAt with the coupled base acceleration is the arm-on-base wrench, so the same cost and
// constraints apply unchanged.
//
// Diagnostics per planning call: nlopt_status, evals (cost evaluations), horizon_cost (the
// predicted integral of G over the horizon, the effort term excluded).
#ifndef BASEREACT_PLANNERS_HORIZON_HORIZON_H_
#define BASEREACT_PLANNERS_HORIZON_HORIZON_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/planner.h"
#include "model/redundancy.h"
#include "model/rollout.h"
#include "optim/reaction_objective.h"
#include "settings/settings.h"

namespace basereact {

// The keys of [planners.horizon], one field each. What each means, its unit and range: its entry
// in Declaration() (horizon.cc), listed in docs/settings.md; the symbols are the ones above.
struct HorizonSettings {
  int horizon_steps = 0;         // planner steps; 0 = to T
  int knots = 6;                 // K
  bool continuous = false;       // c_0 fixed
  int eval_substeps = 3;         // dt_c ~ step / eval_substeps
  double accel_weight = 0.05;    // N^2 s^4 / rad^2
  double friction_weight = 0;    // s: of the friction term (reaction_objective.h); off: measured
  std::string algorithm = "LM";  // "LM" or an NLopt name
  int max_evals = 120;           // warm-started calls
  int first_max_evals = 400;     // the cold first call
  double xtol_rel = 1e-3;        // on z
  double ftol_rel = 1e-3;        // on J
  double initial_step = 2;       // rad/s^2
  double warm_step = 0.5;        // rad/s^2
  double accel_bound = 200;      // rad/s^2
  double fd_step = 1e-4;         // rad/s^2
  int broyden_updates = 3;       // LM only
  std::vector<int> redundant;    // 1-based; empty = BestPartition

  static const SettingsDeclaration<HorizonSettings>& Declaration();
};

class HorizonPlanner : public Planner {
 public:
  explicit HorizonPlanner(HorizonSettings settings) : settings_(std::move(settings)) {}

  void Reset(const PlannerSetup& setup) override;
  void Plan(const PlannerState& state, JointPlan* plan) override;
  std::vector<std::string> DiagnosticNames() const override;
  void Diagnostics(double t, std::vector<double>* values) const override;
  std::vector<std::pair<std::string, std::string>> Info() const override;

  // After Reset: the partition in use; after Plan: the latest search.
  const Partition& partition() const { return partition_; }
  int last_status() const { return status_; }
  int last_evals() const { return evals_; }
  double last_horizon_cost() const { return horizon_cost_; }
  // Cost evaluations and their wall time summed over all Plan calls since Reset.
  long total_evals() const { return total_evals_; }
  double total_eval_s() const { return total_eval_s_; }

  // Which Levenberg-Marquardt runs "LM": ours (the default) or Eigen's MINPACK port; for the
  // comparison in bench/optim_bench.cc, not a setting.
  enum class LeastSquaresMethod { kOwn, kEigen };
  void set_least_squares(LeastSquaresMethod method) { least_squares_ = method; }

 private:
  // Piecewise-linear accelerations of the redundant joints: r x K control values, knot k at
  // absolute time t0 + k h, zero outside [t0, t0 + (K - 1) h].
  struct Profile {
    double t0 = 0, h = 1;
    Eigen::MatrixXd c;
    // Velocity change from t0 to t (r), exact integral of the profile.
    Eigen::VectorXd VelocityChange(double t) const;
    // Mean acceleration over [t, t + dt] (r).
    Eigen::VectorXd Mean(double t, double dt) const;
    // Acceleration at t (r).
    Eigen::VectorXd At(double t) const;
  };

  // One search: the horizon, the state it starts from and the map z -> profile.
  struct Problem {
    double t_i = 0, t_h = 0;
    optim::RolloutGrid grid;  // the coarse ticks over the horizon
    const PlannerState* state = nullptr;
    int K = 0;            // knots of this horizon's profile
    int first = 1;        // index of the first free knot: 1 when c_0 is fixed, else 0
    int m = 0;            // free directions per joint: K - 2 - first
    Eigen::VectorXd c0;   // fixed first knot per joint (first = 1)
    Eigen::VectorXd x_p;  // K - 1 - first per joint: minimum-norm particular solution, stacked
    Eigen::MatrixXd N;    // (K - 1 - first) x m, shared by all joints
  };

  // The parametrization: the knot profile for the variables z.
  Profile MakeProfile(const Problem& problem, const double* z) const;
  // Arm accelerations with the redundant ones set, the rest solving the path at `point`.
  Eigen::VectorXd Accelerations(const RolloutPoint& point, const Eigen::VectorXd& qdd_r) const;
  // The objective J(z) (optim::ReactionObjective with the profile's tick means): the predicted
  // integral of G + accel_weight |qdd_r|^2 over the horizon; `residuals`, when given, receives
  // the vector whose squared norm is J. Keeps the best z evaluated. Never throws.
  double Cost(const Problem& problem, const double* z, Eigen::VectorXd* residuals = nullptr);
  // Levenberg-Marquardt on the cost's residuals from z within `budget` evaluations; returns
  // an NLopt result code.
  int LeastSquares(const Problem& problem, const std::vector<double>& z, int budget);
  // NLopt from z until `budget` evaluations in this call; returns NLopt's result code.
  int NloptSearch(const Problem& problem, const std::vector<double>& z, int budget, bool warm);
  // z whose profile best fits (least squares over the coarse ticks) the redundant joints'
  // accelerations of the minimum-norm motion with self-motion damping over the horizon; zero
  // when that rollout fails.
  std::vector<double> MinimumNormStart(const Problem& problem);
  // The horizon, its coarse ticks and the velocity condition from the measured state.
  Problem MakeProblem(const PlannerState& state) const;
  // The previous profile resampled at the new knots and projected onto the new condition.
  std::vector<double> WarmStart(const Problem& problem) const;
  // The better of rest and the minimum-norm fit (two cost evaluations).
  std::vector<double> ColdStart(const Problem& problem);
  // The search from z (LM or NLopt); returns the NLopt result code.
  int Search(const Problem& problem, const std::vector<double>& z, bool warm);
  // A cold search after a failed warm one (the first call's budget, on top of the warm one's).
  void Restart(const Problem& problem);
  // Rolls the chosen profile (previous_) out over the first step into the plan.
  void Apply(const PlannerState& state, JointPlan* plan);
  // Plans rest for the redundant joints after the maneuver.
  void PlanHold(const PlannerState& state, JointPlan* plan);

  HorizonSettings settings_;
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
  Partition partition_;
  std::vector<int> task_rows_;  // rows of [x y z rx ry rz] the path prescribes
  int rows_ = 0;
  std::string partition_choice_;

  // warm start
  bool have_previous_ = false;
  Profile previous_;

  // the search in progress
  std::unique_ptr<optim::ReactionObjective> objective_;
  LeastSquaresMethod least_squares_ = LeastSquaresMethod::kOwn;
  std::vector<double> best_z_;
  double best_cost_ = 0, best_g_ = 0;
  int evals_ = 0, status_ = 0;
  double horizon_cost_ = 0;
  long total_evals_ = 0;
  double total_eval_s_ = 0;
};

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_HORIZON_HORIZON_H_
