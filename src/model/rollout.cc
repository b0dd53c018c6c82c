#include "model/rollout.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "sys/errors.h"
#include "sys/interrupt.h"

namespace basereact {

namespace {

// Scratch data for kinematics only: mj_makeData of a shallow copy of the model whose
// constraint and contact capacities are 0 and whose stack is small. The full data of an arm model
// is ~3 MB of buffer and ~10 MB of stack (njmax 500, nconmax 100), zeroed at every planner
// Reset (its cost: docs/planning-cost.md); this one is ~20 kB. The kinematic stages the
// rollouts and reaction models call (mj_kinematics .. mj_rne, mj_rnePostConstraint,
// mj_sensorAcc, the Jacobians) use no constraint or contact arrays (the scratch data's nefc and
// ncon stay 0) and a stack of a few (nv + nbody) x 6 numbers; MuJoCo checks the stack against
// the data's own size (mj_stackAlloc), so an overflow would be a RunError, not a silent one.
DataPtr MakeKinematicData(const mjModel* m) {
  InstallMujocoHandlers();
  mjModel shallow = *m;  // the same arrays (pointers into m's buffer): only sizes change
  shallow.njmax = 0;
  shallow.nconmax = 0;
  shallow.nstack = std::min(m->nstack, 10000 + 50 * m->nv * m->nv + 100 * m->nbody);
  mjData* d = nullptr;
  MujocoGuarded("mj_makeData", [&] { d = mj_makeData(&shallow); });
  if (!d) throw RunError("mj_makeData failed");
  return DataPtr(d);
}

thread_local long rollout_evaluations = 0;  // RolloutEvaluationsOnThisThread

}  // namespace

long RolloutEvaluationsOnThisThread() { return rollout_evaluations; }

KinematicRollout::KinematicRollout(const PlannerSetup& setup)
    : setup_(setup),
      rows_(TaskRows(setup.task)),
      scratch_(MakeKinematicData(setup.model)),
      pos_vel_(setup.model) {}

const RolloutPoint& KinematicRollout::Evaluate(double t, const Eigen::VectorXd& qpos,
                                               const Eigen::VectorXd& qvel, double dt) {
  if (dt == 0) dt = setup_.sim_dt;
  ++rollout_evaluations;
  const mjModel* m = setup_.model;
  const ArmIndex& arm = *setup_.arm;
  mjData* d = scratch_.get();

  // state -> kinematics, dynamics, end-effector
  mju_copy(d->qpos, qpos.data(), m->nq);
  mju_copy(d->qvel, qvel.data(), m->nv);
  pos_vel_.Compute(d, /*with_inertia=*/arm.floating);  // M and bias only for the base coupling
  point_.t = t;
  point_.qd_a.resize(arm.n());
  for (int i = 0; i < arm.n(); ++i) point_.qd_a(i) = qvel(arm.dofs[i]);
  ComputeBaseCoupling(m, d, arm, &point_.coupling);
  ComputeEndEffector(m, d, arm, &point_.ee, drift_forces_);
  ComputeTaskModel(arm, point_.ee, point_.coupling, rows_, &point_.task);

  // commanded task acceleration: xdd_d + kd (xd_d - xd) + kp (x_d - x)
  // (the feedforward is the path's mean acceleration over the tick, which the constant
  // acceleration of the tick reproduces exactly; the instantaneous one would lag by dt/2)
  // (a rollout's next tick starts where this one's feedforward ended: the sample at t + dt is
  // kept and reused when the next call's t is that same number)
  const PoseSample ref = t == next_t_ ? next_ : PathSample(t);
  next_t_ = t + dt;
  next_ = PathSample(next_t_);
  const PoseSample& next = next_;
  point_.error = PoseError(ref, point_.ee.p, point_.ee.R);
  Vector6d vel_ref, acc_ref;
  vel_ref << ref.v, ref.w;
  acc_ref << (next.v - ref.v) / dt, (next.w - ref.w) / dt;
  Vector6d cmd =
      acc_ref + setup_.gains.kd * (vel_ref - point_.ee.vel) + setup_.gains.kp * point_.error;
  point_.xdd_cmd.resize(rows_.size());
  for (size_t r = 0; r < rows_.size(); ++r) point_.xdd_cmd(r) = cmd(rows_[r]);
  return point_;
}

const PoseSample& KinematicRollout::PathSample(double t) {
  constexpr size_t kSlots = size_t{1} << kPathCacheBits;
  if (cached_path_ != setup_.path) {  // the first call, or another path: nothing known of it
    cached_path_ = setup_.path;
    latest_path_t_ = -std::numeric_limits<double>::infinity();
    path_valid_.assign(path_valid_.size(), 0);
  }
  // a forward pass asks for every time once: the cache is made when a rollout goes back (by
  // more than half a tick: consecutive calls of a forward pass meet at the same time up to
  // rounding, state.time = k dt against t0 + j dt)
  if (!path_cache_ && t > latest_path_t_ - 0.5 * setup_.sim_dt) {
    latest_path_t_ = std::max(latest_path_t_, t);
    uncached_ = setup_.path->Evaluate(t);
    return uncached_;
  }
  if (!path_cache_) {
    path_cache_.reset(new PoseSample[kSlots]);  // Eigen members: not zeroed
    path_keys_.assign(kSlots, 0);
    path_valid_.assign(kSlots, 0);
  }
  uint64_t key;
  std::memcpy(&key, &t, sizeof key);
  // Fibonacci hashing: the top bits of key * 2^64 / phi (times k dt differ in low mantissa bits)
  const size_t slot = (key * 0x9E3779B97F4A7C15ull) >> (64 - kPathCacheBits);
  if (!path_valid_[slot] || path_keys_[slot] != key) {
    path_cache_[slot] = setup_.path->Evaluate(t);
    path_keys_[slot] = key;
    path_valid_[slot] = 1;
  }
  return path_cache_[slot];
}

void KinematicRollout::Run(double t0, int ticks, const AccelerationLaw& law, Eigen::VectorXd* qpos,
                           Eigen::VectorXd* qvel, JointPlan* plan, double dt) {
  const mjModel* m = setup_.model;
  const ArmIndex& arm = *setup_.arm;
  if (dt == 0) dt = setup_.sim_dt;
  if (plan && dt != setup_.sim_dt)
    throw std::logic_error("plans are sampled on the simulation tick");
  for (int k = 0; k < ticks; ++k) {
    // a stop request (interrupt.h) ends a long rollout at the next tick (one atomic load per
    // tick; many callers roll out a few ticks at a time, so no tick may be skipped)
    ThrowIfStopped();
    // the law's accelerations; locked joints stay still
    const RolloutPoint& point = Evaluate(t0 + k * dt, *qpos, *qvel, dt);
    Eigen::VectorXd qdd_a = law(point);
    for (int i = 0; i < arm.n(); ++i) {
      if (setup_.locked[i]) qdd_a(i) = 0;
    }
    if (plan) plan->Append(ArmPositions(*qpos), point.qd_a, qdd_a);

    // exact step for constant acceleration over the tick
    // (FullAcceleration's formula, into the rollout's own buffers)
    qdd_.setZero(m->nv);
    for (int i = 0; i < arm.n(); ++i) qdd_(arm.dofs[i]) = qdd_a(i);
    if (arm.floating) qdd_.segment(arm.free_dof, 6) = point.coupling.G * qdd_a + point.coupling.g;
    qvel_mid_ = *qvel + 0.5 * dt * qdd_;
    mj_integratePos(m, qpos->data(), qvel_mid_.data(), dt);
    *qvel += dt * qdd_;
  }
}

Eigen::VectorXd KinematicRollout::ArmPositions(const Eigen::VectorXd& qpos) const {
  const ArmIndex& arm = *setup_.arm;
  Eigen::VectorXd q(arm.n());
  for (int i = 0; i < arm.n(); ++i) q(i) = qpos(arm.qpos[i]);
  return q;
}

void PlanToNextStep(const PlannerSetup& setup, KinematicRollout* rollout, const PlannerState& state,
                    const AccelerationLaw& law, JointPlan* plan) {
  int ticks = TicksUntil(state.time, setup.NextStepBoundary(state.time), setup.sim_dt);
  plan->Reset(state.time, setup.sim_dt, setup.arm->n());
  Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
  rollout->Run(state.time, ticks, law, &qpos, &qvel, plan);
}

Eigen::MatrixXd PredictArmVelocities(Planner& planner, const PlannerSetup& setup,
                                     KinematicRollout* rollout, double t_end) {
  const int ticks = TicksUntil(0, t_end, setup.sim_dt);
  const ArmIndex& arm = *setup.arm;
  Eigen::MatrixXd qd(arm.n(), ticks + 1);
  PlannerState state;
  state.qpos = setup.qpos0;
  state.qvel = setup.qvel0;
  JointPlan plan;
  Eigen::VectorXd q, qd_ref, qdd;
  int k = 0;
  // plan, follow the plan's accelerations exactly, re-plan where it ends
  while (k < ticks) {
    state.time = k * setup.sim_dt;
    planner.Plan(state, &plan);
    const int n =
        std::min(ticks - k, std::max(1, TicksUntil(state.time, plan.end_time(), setup.sim_dt)));
    rollout->Run(
        state.time, n,
        [&](const RolloutPoint& p) {
          qd.col(k++) = p.qd_a;
          plan.Evaluate(p.t, &q, &qd_ref, &qdd);
          return qdd;
        },
        &state.qpos, &state.qvel, nullptr);
  }
  for (int i = 0; i < arm.n(); ++i) qd(i, ticks) = state.qvel(arm.dofs[i]);
  return qd;
}

void KnotSeries::Reset(double t0, double dt) {
  t0_ = t0;
  dt_ = dt;
  values_.clear();
}

double KnotSeries::At(double t) const {
  if (values_.empty()) return 0;
  int k = static_cast<int>(std::floor((t - t0_) / dt_ + 1e-9));
  return values_[std::clamp<int>(k, 0, static_cast<int>(values_.size()) - 1)];
}

Partition StartPartition(const PlannerSetup& setup, const Eigen::MatrixXd& A,
                         const std::vector<int>& pinned, const std::string& planner,
                         std::string* choice) {
  std::vector<int> free = FreeJoints(setup);
  const int rows = static_cast<int>(A.rows());
  if (static_cast<int>(free.size()) <= rows) {
    throw InputError(fmt::format("{}: {} free joint(s) for {} task coordinates: no redundancy",
                                 planner, free.size(), rows));
  }
  const int redundancy = static_cast<int>(free.size()) - rows;
  Partition partition;
  if (pinned.empty()) {
    partition = BestPartition(A, free);
    *choice = "automatic (best-conditioned A_n at the start)";
  } else {
    std::vector<int> redundant;
    for (int j : pinned) {
      if (j < 1 || j > setup.arm->n() || setup.locked[j - 1]) {
        throw InputError(fmt::format("{}: redundant joint {} is not a free joint", planner, j));
      }
      if (std::find(redundant.begin(), redundant.end(), j - 1) != redundant.end()) {
        throw InputError(fmt::format("{}: redundant joint {} given twice", planner, j));
      }
      redundant.push_back(j - 1);
    }
    if (static_cast<int>(redundant.size()) != redundancy) {
      throw InputError(fmt::format("{}: give {} redundant joint(s) (the redundancy), not {}",
                                   planner, redundancy, redundant.size()));
    }
    partition = PartitionWithRedundant(A, free, redundant);
    *choice = "set";
  }
  if (!(partition.sigma_min > 1e-6)) {
    throw InputError(fmt::format("{}: A_n is singular at the start with redundant joints {}",
                                 planner, OneBased(partition.redundant)));
  }
  return partition;
}

std::vector<int> FreeJoints(const PlannerSetup& setup) {
  std::vector<int> free;
  for (int i = 0; i < setup.arm->n(); ++i) {
    if (!setup.locked[i]) free.push_back(i);
  }
  return free;
}

Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& A) {
  return A.completeOrthogonalDecomposition().pseudoInverse();
}

double MinSingularValue(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0;
  // a diverged state: Eigen's SVD of non-finite entries is undefined (it can read out of bounds)
  if (!A.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  return svd.singularValues().minCoeff();
}

int TicksUntil(double t0, double t1, double dt) {
  return std::max(1, static_cast<int>(std::ceil((t1 - t0) / dt - 1e-6)));
}

}  // namespace basereact
