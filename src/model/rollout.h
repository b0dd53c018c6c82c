/// \file
/// Kinematic rollout of a planner's acceleration law on scratch data.
///
/// Planners that resolve the path at the acceleration level (the baselines, and any planner that
/// shapes redundant motion) integrate their law tick by tick from the measured state:
///   qdd_a = law(point),  qdd_b = G qdd_a + g (floating base),
///   qd(t + dt) = qd + dt qdd,  q(t + dt) = q (+) dt (qd + dt/2 qdd),
/// exact for piecewise-constant acceleration, which is what JointPlan stores. The law sees the
/// task model xdd = A qdd_a + h and the commanded task acceleration with path feedback.
#ifndef BASEREACT_MODEL_ROLLOUT_H_
#define BASEREACT_MODEL_ROLLOUT_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "model/dynamics.h"
#include "model/joint_plan.h"
#include "model/kinematics.h"
#include "model/model.h"
#include "model/planner.h"
#include "model/redundancy.h"

namespace basereact {

/// The state of a rollout at one tick, as an acceleration law sees it.
struct RolloutPoint {
  double t = 0;             ///< time (s)
  Eigen::VectorXd qd_a;     ///< arm joint velocities (n)
  EndEffector ee;           ///< pose, velocity, Jacobian, drift
  BaseCoupling coupling;    ///< base acceleration model (floating)
  TaskModel task;           ///< xdd_task = A qdd_a + h   (rows x n)
  Vector6d error;           ///< pose error [p_d - p; log(R_d R^T)]
  Eigen::VectorXd xdd_cmd;  ///< commanded task acceleration (rows), with feedback
};

/// Arm joint accelerations (n) for a point; must be zero on locked joints.
using AccelerationLaw = std::function<Eigen::VectorXd(const RolloutPoint&)>;

/// Point evaluations (KinematicRollout::Evaluate calls, each one tick of a rollout) made on the
/// calling thread since it started: the planners' work in a unit that neither the machine nor the
/// build changes (the run's plan_rollout_ticks_per_tick, docs/planning-cost.md).
/// \return the count (>= 0)
long RolloutEvaluationsOnThisThread();

/// Integrates an acceleration law from a state on scratch data (the formulas above).
class KinematicRollout {
 public:
  /// \param[in] setup  the run's setup; must outlive the rollout (it is referenced)
  explicit KinematicRollout(const PlannerSetup& setup);

  /// Evaluates the point at time t for the state (qpos, qvel); the feedforward is the path's mean
  /// acceleration over [t, t + dt] (dt = 0: the simulation tick).
  /// \param[in] t  time (s)
  /// \param[in] qpos  positions (dim model.nq)
  /// \param[in] qvel  velocities (dim model.nv)
  /// \param[in] dt  the feedforward's averaging interval (s); 0: setup.sim_dt
  /// \return the point, valid until the next Evaluate or Run
  const RolloutPoint& Evaluate(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
                               double dt = 0);

  /// Integrates the law from state (qpos, qvel) at t0 for `ticks` ticks of `dt` (0: the
  /// simulation tick setup.sim_dt). Knots are appended to `plan` when it is not null (plans are on
  /// the simulation tick, so then dt must be 0). On return qpos, qvel hold the final state.
  /// Optimizing planners evaluate candidates with coarser ticks.
  /// \param[in] t0  start time (s)
  /// \param[in] ticks  number of ticks to integrate
  /// \param[in] law  the acceleration law (arm joints, dim n, rad/s^2)
  /// \param[in,out] qpos  positions (dim model.nq)
  /// \param[in,out] qvel  velocities (dim model.nv)
  /// \param[out] plan  the knots (n arm joints), or null
  /// \param[in] dt  the tick (s); 0: setup.sim_dt
  void Run(double t0, int ticks, const AccelerationLaw& law, Eigen::VectorXd* qpos,
           Eigen::VectorXd* qvel, JointPlan* plan, double dt = 0);

  /// Whether Evaluate leaves the drift's force recursion (cfrc_int, cfrc_ext at qacc = 0) in the
  /// scratch data, for a law that reads it (ComputeReactionModel's after_drift). Default false:
  /// the drift then computes only the body accelerations it needs (the same drift, bit for bit).
  /// \param[in] keep  true: run the full mj_rnePostConstraint for the drift
  void set_drift_forces(bool keep) { drift_forces_ = keep; }

  /// Scratch data at the last evaluated point (positions, velocities, M and the end-effector
  /// computed), for laws that need more quantities there, e.g. the reaction model. The geoms'
  /// poses are not computed (ScratchPosVel), and the drift's forces only with set_drift_forces.
  /// \return the rollout's scratch data (owned by it; valid for its lifetime)
  mjData* scratch() { return scratch_.get(); }

  /// Arm joint angles (n) out of a full qpos.
  /// \param[in] qpos  positions (dim model.nq)
  /// \return the arm joint angles (dim arm.n(), rad)
  Eigen::VectorXd ArmPositions(const Eigen::VectorXd& qpos) const;

 private:
  const PlannerSetup& setup_;
  std::vector<int> rows_;
  DataPtr scratch_;
  ScratchPosVel pos_vel_;      // the position and velocity stages on scratch_
  bool drift_forces_ = false;  // set_drift_forces
  RolloutPoint point_;
  double next_t_ = std::numeric_limits<double>::quiet_NaN();  // the last feedforward's end (s)
  PoseSample next_;                                           // the path there

  /// The path at time t (s), from a direct-mapped cache keyed by t's exact bits: optimizing
  /// planners roll out at the same knot times again and again (global: 121 coarse knots per
  /// rollout), and CartesianPath::Evaluate (sines, cosines, a rotation) is pure, so a hit returns
  /// the very numbers a new evaluation would. A single forward pass (rns, pseudoinverse, the
  /// execution rollout) asks for every time once, so the cache is only made when a rollout goes
  /// back, to a time more than half a tick before the latest one asked for (a search rolling
  /// out again from its start): until then a sample is evaluated directly, and the cache's
  /// 120 kB are never touched (no first-touch page faults in a forward pass;
  /// docs/planning-cost.md).
  /// \param[in] t  time (s)
  /// \return the path's sample at t (valid until the next call)
  const PoseSample& PathSample(double t);
  // (the keys and flags apart from the samples: a lookup reads 9 bytes of a 4.6 kB table, not a
  // slot of the 120 kB one, and nothing of the samples' memory is touched before it is used)
  static constexpr int kPathCacheBits = 9;    // 512 slots, ~120 kB: every coarse knot of global
  std::vector<uint64_t> path_keys_;           // t's bits per slot
  std::vector<uint8_t> path_valid_;           // the slot holds a sample
  std::unique_ptr<PoseSample[]> path_cache_;  // made when a rollout first goes back; uninitialized
  const CartesianPath* cached_path_ = nullptr;  // the path the cache holds samples of
  // before the cache: the latest time asked (s) and its sample
  double latest_path_t_ = -std::numeric_limits<double>::infinity();
  PoseSample uncached_;
  Eigen::VectorXd qdd_, qvel_mid_;  // Run's full acceleration and mid-tick velocity (nv)
};

/// Plans from the measured state up to the next paper planner step boundary with `law`: the
/// replanning pattern of the step-wise planners.
/// \param[in] setup  the run's setup (as given to Planner::Reset)
/// \param[in] rollout  a rollout made from `setup`
/// \param[in] state  the measured state at state.time (s)
/// \param[in] law  the acceleration law (arm joints, dim n, rad/s^2)
/// \param[out] plan  the reference from state.time to the next step boundary
void PlanToNextStep(const PlannerSetup& setup, KinematicRollout* rollout, const PlannerState& state,
                    const AccelerationLaw& law, JointPlan* plan);

/// The motion `planner` would make if its plans were followed exactly (no tracking error): from
/// the setup's initial state it plans, the plan's accelerations are integrated at the simulation
/// tick (Run above), and it plans again from the state reached, until t_end. Returns the arm
/// joint velocities at the ticks k sim_dt, k = 0..TicksUntil(0, t_end, sim_dt) (n x (ticks + 1),
/// rad/s). `planner` must have been Reset with `setup`; its RunErrors propagate.
/// \param[in,out] planner  the planner, Reset with `setup` (its Plan is called)
/// \param[in] setup  the run's setup (initial state qpos0, qvel0; sim_dt)
/// \param[in,out] rollout  a rollout made from `setup` (its scratch data is overwritten)
/// \param[in] t_end  the end of the prediction (s)
/// \return arm joint velocities (arm.n() x (ticks + 1), rad/s)
Eigen::MatrixXd PredictArmVelocities(Planner& planner, const PlannerSetup& setup,
                                     KinematicRollout* rollout, double t_end);

/// One value per knot of the current plan (a planner diagnostic), looked up by time.
class KnotSeries {
 public:
  /// Empties the series: knots will start at t0 (s), spaced dt (s).
  /// \param[in] t0  the first knot's time (s)
  /// \param[in] dt  the knots' spacing (s)
  void Reset(double t0, double dt);
  /// Appends the next knot's value.
  /// \param[in] value  the knot's value (the diagnostic's unit)
  void Push(double value) { values_.push_back(value); }
  /// Value of the knot at or before t (0 when empty).
  /// \param[in] t  time (s)
  /// \return the value (clamped to the first or last knot outside the series)
  double At(double t) const;

 private:
  double t0_ = 0, dt_ = 1;
  std::vector<double> values_;
};

/// The partition a whole-maneuver planner keeps (redundancy.h) at the task matrix A of the
/// initial state: BestPartition over the free joints, or the one with the 1-based redundant
/// joints `pinned`. `choice` receives how it was chosen. InputErrors prefixed "<planner>: " when
/// the task leaves no redundancy, a pinned joint is not free, given twice or of the wrong count,
/// or A_n is singular.
/// \param[in] setup  the run's setup (setup.locked, setup.arm)
/// \param[in] A  the task matrix at the initial state (rows x n; m/rad or rad/rad)
/// \param[in] pinned  1-based redundant joints (empty: BestPartition)
/// \param[in] planner  the planner's name, for messages
/// \param[out] choice  "automatic (best-conditioned A_n at the start)" or "set"
/// \return the partition (0-based joint indices)
Partition StartPartition(const PlannerSetup& setup, const Eigen::MatrixXd& A,
                         const std::vector<int>& pinned, const std::string& planner,
                         std::string* choice);

/// Indices of the arm joints that are not locked.
/// \param[in] setup  the run's setup (setup.locked: per arm joint)
/// \return 0-based arm joint indices, increasing (dim <= n)
std::vector<int> FreeJoints(const PlannerSetup& setup);

/// Moore-Penrose pseudo-inverse via complete orthogonal decomposition.
/// \param[in] A  any matrix (rows x cols)
/// \return A^+ (cols x rows)
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& A);

/// Smallest singular value of A (0 for an empty matrix, NaN for one with a non-finite entry).
/// \param[in] A  any matrix (rows x cols)
/// \return sigma_min (A's units)
double MinSingularValue(const Eigen::MatrixXd& A);

/// Number of ticks of `dt` from t0 to reach t1 (at least 1).
/// \param[in] t0  start time (s)
/// \param[in] t1  end time (s)
/// \param[in] dt  the tick (s), > 0
/// \return ceil((t1 - t0) / dt) (within 1e-6 of a tick), at least 1
int TicksUntil(double t0, double t1, double dt);

}  // namespace basereact

#endif  // BASEREACT_MODEL_ROLLOUT_H_
