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
                                     int redundant, double accel_weight, double friction_weight)
    : setup_(setup),
      rollout_(rollout),
      task_rows_(TaskRows(setup.task)),
      redundant_(redundant),
      accel_weight_(accel_weight),
      sf_(std::sqrt(setup.w_force)),
      sm_(std::sqrt(setup.w_moment)),
      sa_(std::sqrt(accel_weight)) {
  const Eigen::VectorXd& f = setup.joint_friction;
  if (friction_weight > 0 && f.size() > 0 && f.maxCoeff() > 0 && setup.stiction_speed > 0) {
    friction_ = std::sqrt(friction_weight * setup.w_moment) * f;
    inv_stiction_speed_ = 1 / setup.stiction_speed;
  }
}

double ReactionObjective::AddFriction(const RolloutPoint& p, const Eigen::VectorXd& qdd_a, int k,
                                      double s, Eigen::VectorXd* residuals) const {
  // sum_j (sqrt(w_f W_M) f_j)^2 rho_j, rho_j = |qdd_j| exp(-(qd_j / v_s)^2) / (sqrt(pi) v_s) the
  // density of the joint's zero crossings in time; its residuals scaled by s
  double sum = 0;
  const int at = per_tick() * k + 6 + redundant_;
  for (int j = 0; j < friction_.size(); ++j) {
    const double x = p.qd_a(j) * inv_stiction_speed_;
    const double rate = std::abs(qdd_a(j)) * inv_stiction_speed_ / std::sqrt(M_PI);
    const double r = friction_(j) * std::sqrt(rate) * std::exp(-0.5 * x * x);
    sum += r * r;
    if (residuals) (*residuals)(at + j) = s * r;
  }
  return sum;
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
  if (friction_.size() > 0) {
    cost_ += weight * AddFriction(p, motion.qdd_a, k, std::sqrt(weight * dt), residuals);
  }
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
