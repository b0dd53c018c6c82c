#include "optim/reaction_objective.h"

#include <cmath>
#include <utility>

#include "model/reaction.h"
#include "model/reaction_model.h"

namespace basereact {
namespace optim {
namespace {

// Thrown inside a rollout to abandon a failed candidate (caught in Evaluate).
struct CandidateFailed {};

}  // namespace

ReactionObjective::ReactionObjective(const PlannerSetup& setup, KinematicRollout* rollout,
                                     int redundant, double accel_weight)
    : setup_(setup),
      rollout_(rollout),
      task_rows_(TaskRows(setup.task)),
      redundant_(redundant),
      accel_weight_(accel_weight),
      sf_(std::sqrt(setup.w_force)),
      sm_(std::sqrt(setup.w_moment)),
      sa_(std::sqrt(accel_weight)) {}

double ReactionObjective::ReactionCostAt(const RolloutPoint& point,
                                         const Eigen::VectorXd& qdd_a) const {
  const mjModel* m = setup_.model;
  const ArmIndex& arm = *setup_.arm;
  Wrench w =
      ReactionAt(m, rollout_->scratch(), arm, FullAcceleration(m, arm, point.coupling, qdd_a));
  return ReactionCost(w, setup_.w_force, setup_.w_moment);
}

bool ReactionObjective::AddTick(const RolloutPoint& p, int k, double weight, double dt,
                                const TickMotion& motion, Eigen::VectorXd* residuals) {
  // the lost-path check against the (offset) reference, then the wrench at the scratch state
  const bool offset = motion.offset.size() > 0;
  for (size_t r = 0; r < task_rows_.size(); ++r) {
    double error = p.error(task_rows_[r]) + (offset ? motion.offset(r) : 0.0);
    if (!(std::abs(error) < kLostPath)) return false;
  }
  if (!p.qd_a.allFinite() || !motion.qdd_a.allFinite()) return false;
  const mjModel* m = setup_.model;
  const ArmIndex& arm = *setup_.arm;
  Wrench w =
      ReactionAt(m, rollout_->scratch(), arm, FullAcceleration(m, arm, p.coupling, motion.qdd_a));
  if (residuals) {
    const int at = per_tick() * k;
    double s = std::sqrt(weight * dt);
    residuals->segment<3>(at) = (s * sf_) * w.force;
    residuals->segment<3>(at + 3) = (s * sm_) * w.moment;
    residuals->segment(at + 6, redundant_) = (s * sa_) * motion.qdd_r;
  }
  double g = weight * ReactionCost(w, setup_.w_force, setup_.w_moment);
  g_ += g;
  cost_ += g + weight * accel_weight_ * motion.qdd_r.squaredNorm();
  return true;
}

double ReactionObjective::Evaluate(const RolloutGrid& grid, const Eigen::VectorXd& qpos0,
                                   const Eigen::VectorXd& qvel0, const TickLaw& law,
                                   Eigen::VectorXd* residuals, double* g_integral,
                                   RolloutCheckpoints* record) {
  if (residuals) residuals->setZero(ResidualSize(grid));
  cost_ = 0;
  g_ = 0;
  if (record) {
    record->qpos.resize(qpos0.size(), grid.ticks + 1);
    record->qvel.resize(qvel0.size(), grid.ticks + 1);
    record->cost.resize(grid.ticks + 1);
    record->g.resize(grid.ticks + 1);
  }
  return RollOut(grid, 0, qpos0, qvel0, law, residuals, g_integral, record);
}

double ReactionObjective::EvaluateFrom(const RolloutGrid& grid, const RolloutCheckpoints& recorded,
                                       int from, const TickLaw& law, Eigen::VectorXd* residuals,
                                       double* g_integral) {
  cost_ = recorded.cost(from);
  g_ = recorded.g(from);
  return RollOut(grid, from, recorded.qpos.col(from), recorded.qvel.col(from), law, residuals,
                 g_integral, nullptr);
}

double ReactionObjective::RollOut(const RolloutGrid& grid, int from, Eigen::VectorXd qpos,
                                  Eigen::VectorXd qvel, const TickLaw& law,
                                  Eigen::VectorXd* residuals, double* g_integral,
                                  RolloutCheckpoints* record) {
  int k = from;
  TickMotion motion;
  // one tick: the law, its terms (half weight at both ends of the grid); the state before it
  // (Run's qpos, qvel while the law runs) recorded
  auto tick = [&](const RolloutPoint& p) {
    if (record) {
      record->qpos.col(k) = qpos;
      record->qvel.col(k) = qvel;
      record->cost(k) = cost_;
      record->g(k) = g_;
    }
    law(p, k, &motion);
    if (!AddTick(p, k, k == 0 || k == grid.ticks ? 0.5 : 1.0, grid.dt, motion, residuals))
      throw CandidateFailed{};
    ++k;
    return std::move(motion.qdd_a);  // the law sets it afresh at every tick
  };
  double cost = kFailedEvaluation, g = 0;
  try {
    if (from == 0) {
      rollout_->Run(grid.t0, grid.ticks, tick, &qpos, &qvel, nullptr, grid.dt);
    } else {
      // one tick per Run, at the time Run itself computes for tick j (t0 + j dt, bit for bit)
      const AccelerationLaw step = tick;
      for (int j = from; j < grid.ticks; ++j) {
        rollout_->Run(grid.t0 + j * grid.dt, 1, step, &qpos, &qvel, nullptr, grid.dt);
      }
    }
    tick(rollout_->Evaluate(grid.t_end, qpos, qvel, grid.dt));
    cost = Clamped(cost_ * grid.dt);
    g = g_ * grid.dt;
  } catch (...) {  // CandidateFailed, or anything else: never unwind into an optimizer
    cost = kFailedEvaluation;
  }
  if (Failed(cost) && residuals) {
    residuals->setConstant(std::sqrt(kFailedEvaluation / residuals->size()));
  }
  if (g_integral) *g_integral = g;
  return cost;
}

}  // namespace optim
}  // namespace basereact
