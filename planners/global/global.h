// Planner `global`: whole-trajectory optimization of the base reaction (paper Sec. IV.A, eq. 6),
// solved by Rayleigh-Ritz on B-spline admissible functions and NLopt, once, at the start.
//
// Cost (eq. 6) over the maneuver [0, T]:
//   J = integral_0^T (G + accel_weight |qdd_r|^2) dt,   G = W_F |F|^2 + W_M |M|^2   (N^2 s)
// with (F, M) the wrench the sensors would measure, predicted by a kinematic rollout (rollout.h)
// from the initial state at the coarse tick d = T / eval_ticks, ReactionAt at every tick (the
// simulation's own force pipeline), trapezoid rule. As for `horizon`, J is the squared norm of
// the residuals r_k = sqrt(w_k d) [sqrt(W_F) F_k; sqrt(W_M) M_k; sqrt(accel_weight) qdd_r,k].
//
// Partition (eq. 11). The free joints split into non-redundant ones n (as many as task rows) and
// redundant ones r: BestPartition at the initial state, or the setting `redundant`. At every
// tick the non-redundant joints solve the path for what the redundant ones do,
//   qdd_n = A_n^-1 (xdd_cmd - h - A_r qdd_r)                       (task model, rollout.h),
// so the path constraint holds by construction and only the redundant motion is searched.
//
// Admissible functions (eq. 9, q = C phi(t)). Mode "path" (the paper's (a), path specified): the
// redundant joints' velocities are cubic B-splines over S = `intervals` equal intervals,
//   qd_r(t) = C_r phi(t),   phi: the S + 3 basis functions of bspline.h,   C_r: n_r x (S + 3).
// Boundary conditions by `continuity`:
//   "velocity" (default): the first column is the measured initial velocity qd_r(0) and the last
//     is zero (at rest at T); the S + 1 others are the variables. The accelerations qdd_r(0) and
//     qdd_r(T) are free: the reference acceleration may jump at the start and where the arm
//     stops, as `local` and `horizon` allow (on example 1 G at t = 0 is the run's peak).
//   "acceleration": also qdd_r(0) = 0 and qdd_r(T) = 0 (the first two columns at qd_r(0), the
//     last two zero; S - 1 variables): a smooth start and stop, at a higher integral.
// The redundant accelerations are piecewise quadratic and continuous inside (0, T); the positions,
// q_r(t) = q_r(0) + integral qd_r, end wherever the optimum puts them. Every basis function spans
// at most four intervals: the local support that Chung & Desa obtained by partitioning the shape
// functions into beginning, middle and end sets comes with B-splines for free.
// Mode "free_path" (the paper's (b), only the end points given): in addition the end-effector
// path is free. The reference becomes x_d(t) + delta(t), delta a cubic B-spline per task row
// (m or rad) whose first and last three coefficients are zero, so delta, its velocity and its
// acceleration vanish at 0 and T (rest to rest, the end poses exact); its S - 3 middle
// coefficients per row are variables too (the position rows only with free_orientation =
// false). The rollout follows the shifted reference with the same task feedback,
// xdd_cmd += delta'' + kd delta' + kp delta (the offset of a rotation row is added to the
// rotation-vector error: first order in the offset). In this mode the logged path error
// (against the straight line) is the chosen deviation, logged as the diagnostics offset_<row>;
// the end pose is what must be reached. Offsets are bounded only by the rollout staying within
// kLostPath (1 cm) of the shifted reference and A_n staying invertible.
//
// Cost: the shared optim::ReactionObjective (src/optim/reaction_objective.h) with the spline law
// at every coarse knot and the offset reference for its lost-path check; a failed candidate
// costs optim::kFailedEvaluation (the layer's one policy).
//
// The rollout realizes the splines exactly at its knots: the redundant acceleration over a tick
// [t, t + d] is (qd_r(t + d) - qd_r,now) / d, so the integrated velocity is C_r phi at every
// knot (and a measured deviation is removed within one tick when the plan is executed).
//
// Search. Warm start: the planner `warm_start` (default `rns`; any arm planner, with its
// settings from the table `warm_settings`) run open loop on a rollout at the coarse tick d
// (PredictArmVelocities), its redundant velocities fitted by least squares on the coarse knots;
// the better of that fit and rest (all variables zero, which is `unoptimized` in mode "path")
// starts. The search then minimizes J over the coefficients. Default "LM": Levenberg-Marquardt
// (optim/least_squares.h) on the residuals, J = |r|^2; or any algorithm of optim/nlopt_solver.h
// by name (e.g. LD_LBFGS, with the gradient dJ/dx = 2 J_r^T r). Both use the forward-
// difference residual Jacobian J_r (optim::ForwardDifferenceJacobianByColumn, n + 1 rollouts;
// the step fd_step max(1, |x_i|)); the gradient from it drops the O(h) term of the cost's own
// curvature that differencing J would carry (that of the residuals, O(h) r . r'', remains). LM
// needs J_r once per accepted step, where L-BFGS needs the gradient at every point it tries
// (the two compared: docs/planners.md, "Measured notes on the optimizing planners"). With
// `scaling` (default) the search sees y_i = s_i (x_i - x0_i), s_i = |column i of J_r| at the
// stage's start (the square root of the Gauss-Newton Hessian's diagonal), so that a unit step in
// any y_i changes J alike. It matters where metres of offset meet rad/s (mode "free_path"), not
// in mode "path", where all coefficients are rad/s (measured, and full whitening by the
// Hessian, L^-T, against it: the same docs section).
// xtol_rel applies to y, i.e. to the change from the stage's start; initial_step (the
// derivative-free algorithms' first step) is in the coefficients' own units (rad/s, m, rad). In
// mode "free_path" the search runs twice: over the redundant coefficients alone (mode "path"),
// then over all from there, so the free-path result is never worse than the path-specified one.
// Stops at max_evals rollouts in all (counted here, penalized candidates included), at
// ftol_rel / xtol_rel (NLopt's; for LM: a step lowers J by less than ftol_rel J, or moves y by
// less than xtol_rel |y|), or at a stop request (SIGINT / SIGTERM); every outcome is a diagnostic
// (converged = NLopt's tolerance reached), and the best point evaluated is used. The gradient
// there is computed once more and reported (gradient_norm, |dJ/dx|), or, when the solution is
// the best point the search evaluated with its gradient (bit for bit), taken from there.
//
// No repeated work (docs/planning-cost.md, "global's search"). A coefficient's basis function is
// zero before its first knot k_i, so the law, and the rollout, of a point perturbed in x_i equal
// the base point's before k_i: every evaluation with residuals records its state at each knot
// (optim::RolloutCheckpoints), and each column of the Jacobian continues from the record at k_i
// (ReactionObjective::EvaluateFrom, on the same knot times), the residuals before k_i the base
// point's. The same arithmetic on the same inputs: the Jacobian, the search and every output are
// bit-identical to rolling every column out from t = 0 (tests/planners/global_jacobian_test.cc),
// for fewer rollout ticks. evals counts evaluations as before, a column or the best point served
// from memory included, so the budget max_evals is unchanged.
//
// Convergence (optim::IterationObserver): one PlannerIteration per NLopt objective call
// (line-search trial points included; best_cost is the monotone curve; the start is iteration 0,
// the solution with its final gradient the last row) through PlannerSetup::on_iteration; `run`
// writes them to convergence.csv. Planning happens in the first Plan call; later calls roll the
// optimal splines out at the simulation tick from the measured state to the next planner step
// (closed loop on the path through the non-redundant joints and the task feedback). After T the
// splines are at rest: the arm holds.
//
// Floating base: the rollout's task model eliminates the base through momentum (path in the
// inertial frame), ReactionAt with the coupled base acceleration is the arm-on-base wrench: the
// same cost and constraints apply unchanged.
#ifndef BASEREACT_PLANNERS_GLOBAL_GLOBAL_H_
#define BASEREACT_PLANNERS_GLOBAL_GLOBAL_H_

#include <Eigen/Core>
#include <any>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/bspline.h"
#include "model/planner.h"
#include "model/redundancy.h"
#include "model/rollout.h"
#include "optim/iteration_observer.h"
#include "optim/nlopt_solver.h"
#include "optim/reaction_objective.h"
#include "settings/settings.h"

namespace basereact {

enum class GlobalMode { kPath, kFreePath };                // "path" (a) | "free_path" (b)
enum class GlobalContinuity { kVelocity, kAcceleration };  // also qdd_r = 0 at 0, T

// The keys of [planners.global], one field each. What each means, its unit and range: its entry
// in Declaration() (global.cc), listed in docs/settings.md; the symbols are the ones above.
struct GlobalSettings {
  GlobalMode mode = GlobalMode::kPath;
  int intervals = 8;  // S
  GlobalContinuity continuity = GlobalContinuity::kVelocity;
  int eval_ticks = 120;                     // T / d
  std::string warm_start = "rns";           // an arm planner's name, or "none" (rest)
  std::any warm_settings;                   // the warm-start planner's parsed settings (planners.h)
  std::string algorithm = "LM";             // "LM" or an NLopt name
  double initial_step = 0.1;                // rad/s, m, rad (the coefficients' units)
  bool scaling = true;                      // y_i = s_i (x_i - x0_i)
  bool free_orientation = true;             // mode "free_path" only
  int max_evals = 4000;                     // rollouts, whole search
  double ftol_rel = 1e-6, xtol_rel = 1e-8;  // xtol_rel on y
  double fd_step = 1e-6;                    // relative to max(1, |x_i|)
  double accel_weight = 0;                  // N^2 s^4 / rad^2
  double friction_weight = 0;  // s: of the friction term (reaction_objective.h); off: measured
  std::vector<int> redundant;  // 1-based; empty = BestPartition

  // The table `warm_settings` follows the declaration of the planner warm_start names.
  static const SettingsDeclaration<GlobalSettings>& Declaration();
};

class GlobalPlanner : public Planner {
 public:
  GlobalPlanner(GlobalSettings settings, std::unique_ptr<Planner> warm);
  ~GlobalPlanner() override;

  void Reset(const PlannerSetup& setup) override;
  void Plan(const PlannerState& state, JointPlan* plan) override;
  std::vector<std::string> DiagnosticNames() const override;
  void Diagnostics(double t, std::vector<double>* values) const override;
  std::vector<std::pair<std::string, std::string>> Info() const override;

  // After the first Plan: the search's outcome. Costs J in N^2 s (G integrated, plus the
  // accel_weight term); gradients |dJ/dx| in N^2 s per unit of the coefficients (rad/s, m, rad).
  struct Result {
    int status = 0;  // NLopt result code (0: nothing to search)
    int variables = 0;
    long evals = 0;         // cost rollouts of the search (start and warm-start fit included)
    int iterations = 0;     // NLopt's objective calls (line-search points included); LM's steps
    double search_s = 0;    // wall time of the whole first Plan (warm start included)
    double warm_s = 0;      // ... of which predicting the warm-start planner
    double start_cost = 0;  // J at the start point
    double warm_cost = 0;   // J of the warm-start fit (NaN when not used or failed)
    double cost = 0;        // J at the solution (predicted)
    double start_gradient_norm = 0, gradient_norm = 0;  // |dJ/dx| at start and solution
    std::string start;                                  // "warm", "rest"
    std::string warm_failure;  // why the warm start was not used, when it failed
  };
  const Result& result() const { return result_; }
  const Partition& partition() const { return partition_; }

  // J and its gradient for the change y of the searched variables (NLopt's callback); never
  // throws.
  double Objective(const double* y, double* grad);

  // After the first Plan: the forward-difference residual Jacobian (residuals x variables) at
  // the variables x (dim variables), as the search computes it: with `reuse` each perturbed
  // rollout continues from x's own rollout at the first knot its variable's basis function
  // reaches, else every one rolls out from t = 0. The two are bit-identical. For tests.
  Eigen::MatrixXd ResidualJacobian(const Eigen::VectorXd& x, bool reuse);

 private:
  // The discretized problem: coarse knots, basis values there, the fixed coefficients.
  struct Problem;

  // Coefficients of the redundant velocity splines (n_r x nb) and of the path offsets
  // (rows x nb) for the variables x.
  void Unpack(const Eigen::VectorXd& x, Eigen::MatrixXd* Cr, Eigen::MatrixXd* Cd) const;
  // The spline law over one tick [t, t + d] at `point` (the rollout's and the executed plan's):
  // the reference offset by delta = Cd basis(t) (free path; zero otherwise) with its feedback,
  // the redundant joints accelerating from their current velocity to Cr basis(t + d), the
  // others solving the path. `basis`, `rate` are the basis functions' values and derivatives at
  // t, `rate_next`, `basis_next` at t + d (nb each). Returns the arm accelerations (n);
  // qdd_r (n_r) and delta (task rows) are filled.
  Eigen::VectorXd SplineAccelerations(const RolloutPoint& point, const Eigen::MatrixXd& Cr,
                                      const Eigen::MatrixXd& Cd,
                                      const Eigen::Ref<const Eigen::VectorXd>& basis,
                                      const Eigen::Ref<const Eigen::VectorXd>& rate,
                                      const Eigen::Ref<const Eigen::VectorXd>& rate_next,
                                      const Eigen::Ref<const Eigen::VectorXd>& basis_next, double d,
                                      Eigen::VectorXd* qdd_r, Eigen::VectorXd* delta) const;
  // Arm accelerations at `point` with the redundant ones set, the rest solving `xdd`.
  Eigen::VectorXd Accelerations(const RolloutPoint& point, const Eigen::VectorXd& qdd_r,
                                const Eigen::VectorXd& xdd) const;
  // J at x (the rollout); fills the residuals when given and then, with `record`, records the
  // rollout's knots (checkpoints_, for the Jacobian at x); a large finite penalty when the rollout
  // leaves the path or goes non-finite. Never throws.
  double Cost(const Eigen::VectorXd& x, Eigen::VectorXd* residuals, bool record = true);
  // The law of the splines Cr, Cd at the coarse knots (referenced: they must outlive it).
  optim::TickLaw SplineLaw(const Eigen::MatrixXd& Cr, const Eigen::MatrixXd& Cd) const;
  // J at x, which differs from the recorded point only in variables whose basis functions are
  // zero at the knots before `from`: the recorded rollout continued from knot `from`.
  // `residuals` holds the recorded residuals on entry.
  double CostFrom(const Eigen::VectorXd& x, int from, Eigen::VectorXd* residuals);
  // Forward-difference residual Jacobian (r.size() x active) along the first `active` variables
  // at x (residuals r there); with `reuse` the perturbed rollouts continue from x's recorded one
  // when it is recorded (bit-identical either way).
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& r, int active,
                           bool reuse = true);
  // Variables fitted to the warm-start planner's predicted motion (throws on its failure).
  Eigen::VectorXd WarmStart();
  // The variables' scales for a search from a point with residual Jacobian J (scale_).
  void ScaleVariables(const Eigen::MatrixXd& J);
  // One NLopt search over the first J.cols() variables from x (cost f, residuals r and their
  // Jacobian J there), until max_evals rollouts in all. The best point is x0_ with best_y_
  // added to its first variables; returns NLopt's result code.
  int Search(const Eigen::VectorXd& x, double f, const Eigen::MatrixXd& J,
             const Eigen::VectorXd& r);
  // Search's algorithm "LM": Levenberg-Marquardt on the residuals in the scaled variables y
  // (lower <= y <= upper), its Jacobian by Jacobian() (each column continuing from the accepted
  // point's record); the start's residuals r and Jacobian J are known. Returns the outcome as an
  // NLopt result code.
  int LeastSquaresSearch(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  // The discretized problem from the initial state (problem_).
  void MakeProblem(const PlannerState& state);
  // The start (x0_: the better of the warm-start fit and rest); returns its cost, its residuals
  // in r. Fills result_'s start fields.
  double ChooseStart(Eigen::VectorXd* r);
  // Whether x is the search's best point with its evaluation known: then r receives its
  // residuals (best_cost_ its cost), its record is restored and one evaluation is counted.
  bool Recall(const Eigen::VectorXd& x, Eigen::VectorXd* r);
  // The search stages from x (cost f, residuals r, Jacobian J there): one in mode "path", two in
  // "free_path". x, f, r receive the solution; returns the last stage's NLopt result code.
  int RunStages(Eigen::VectorXd* x, double* f, Eigen::VectorXd* r, Eigen::MatrixXd J);
  // The whole search from the initial state.
  void Solve(const PlannerState& state);

  GlobalSettings settings_;
  std::unique_ptr<Planner> warm_;
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
  Partition partition_;
  std::vector<int> task_rows_;
  std::string partition_choice_;
  std::unique_ptr<Problem> problem_;
  std::unique_ptr<optim::ReactionObjective> objective_;
  optim::RolloutCheckpoints checkpoints_;  // the last evaluation with residuals, at its knots
  Eigen::VectorXd checkpoint_x_;           // ... its variables (empty: none recorded)
  bool solved_ = false;
  Result result_;

  // the optimal splines
  Eigen::MatrixXd Cr_, Cd_;

  // search bookkeeping
  Eigen::VectorXd x0_;
  int active_ = 0;  // variables searched: x = x0_ + [y / scale_; 0]
  bool budget_hit_ = false;
  double start_cost_ = 0;
  Eigen::VectorXd start_gradient_;  // dJ/dx at x0_ (known when a stage starts)
  Eigen::VectorXd scale_;           // their scales
  Eigen::VectorXd best_y_;
  double best_cost_ = 0;
  // the best point's evaluation (with a gradient) in the search in progress: x, residuals,
  // dJ/dx (active), its rollout's knots; best_x_ empty when not known
  Eigen::VectorXd best_x_, best_r_, best_gradient_;
  optim::RolloutCheckpoints best_record_;
  long evals_ = 0;
  int iterations_ = 0;
  optim::IterationObserver observer_;
  optim::NloptSolver* solver_ = nullptr;  // the search in progress
};

// Builds `global` from its settings, with the planner list for its warm start.
std::unique_ptr<Planner> MakeGlobalPlanner(const GlobalSettings& settings);

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_GLOBAL_GLOBAL_H_
