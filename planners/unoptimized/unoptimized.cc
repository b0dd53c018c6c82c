#include "planners/unoptimized/unoptimized.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model/redundancy.h"
#include "sys/errors.h"

namespace basereact {

const SettingsDeclaration<UnoptimizedSettings>& UnoptimizedSettings::Declaration() {
  using S = UnoptimizedSettings;
  static const SettingsDeclaration<S> declaration =
      SettingsDeclaration<S>("unoptimized")
          .Integers("held", &S::held,
                    "1-based joints held still; [] = the set whose task matrix stays best "
                    "conditioned over the maneuver (chosen from the model and path)");
  return declaration;
}

Eigen::VectorXd UnoptimizedPlanner::Law(const RolloutPoint& point, const std::vector<int>& solving,
                                        Eigen::MatrixXd* An) {
  // (into the planner's buffers, as Columns and partialPivLu() would: no allocation per tick)
  const int ns = static_cast<int>(solving.size());
  CopyColumns(point.task.A, solving, An);
  lu_.compute(*An);
  rhs_ = point.xdd_cmd - point.task.h;
  qdd_n_ = lu_.solve(rhs_);
  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(setup_.arm->n());
  for (int c = 0; c < ns; ++c) qdd(solving[c]) = qdd_n_(c);
  return qdd;
}

double UnoptimizedPlanner::Score(const std::vector<int>& held) {
  std::vector<int> solving;
  for (int j : FreeJoints(setup_)) {
    if (std::find(held.begin(), held.end(), j) == held.end()) solving.push_back(j);
  }
  // roll the whole maneuver out at the simulation tick; stop as soon as it leaves the path
  // (the smallest sigma_min of A_n over the ticks: ExactMinimum gives JacobiSVD's, bit for bit,
  // with an SVD only where the minimum can be)
  struct LeftPath {};
  score_min_.Reset();
  Eigen::VectorXd qpos = setup_.qpos0, qvel = setup_.qvel0;
  int ticks = TicksUntil(0, setup_.path->duration(), setup_.sim_dt);
  auto law = [&](const RolloutPoint& p) {
    if (!(p.error.head<3>().norm() < 0.01) || !p.qd_a.allFinite()) throw LeftPath{};
    Eigen::VectorXd qdd = Law(p, solving, &an_);
    score_min_.Push(an_);
    return qdd;
  };
  try {
    rollout_->Run(0, ticks, law, &qpos, &qvel, nullptr);
  } catch (const LeftPath&) {
    return -1;
  }
  return score_min_.Minimum();
}

void UnoptimizedPlanner::Reset(const PlannerSetup& setup) {
  setup_ = setup;
  sigma_tracker_.Reset();
  rollout_ = std::make_unique<KinematicRollout>(setup_);
  std::vector<int> free = FreeJoints(setup_);
  const size_t rows = TaskRows(setup_.task).size();
  if (free.size() < rows) throw InputError("unoptimized: fewer free joints than task coordinates");
  const size_t redundancy = free.size() - rows;

  // held joints: as set, or the best-conditioned choice
  if (!settings_.held.empty()) {
    held_.clear();
    for (int j : settings_.held) {
      if (j < 1 || j > setup_.arm->n() || setup_.locked[j - 1]) {
        throw InputError(fmt::format("unoptimized: held joint {} is not a free joint", j));
      }
      held_.push_back(j - 1);
    }
    if (held_.size() != redundancy) {
      throw InputError(fmt::format("unoptimized: hold {} joint(s) (the redundancy), not {}",
                                   redundancy, held_.size()));
    }
    choice_ = "set";
  } else {
    std::vector<std::vector<int>> candidates = Subsets(free, static_cast<int>(redundancy));
    double best = -1;
    std::string scores;
    for (const std::vector<int>& c : candidates) {
      double score = Score(c);
      scores += fmt::format("{}{}: {:.4g}", scores.empty() ? "" : ", ", OneBased(c), score);
      if (score > best) {
        best = score;
        held_ = c;
      }
    }
    if (best <= 0) throw InputError("unoptimized: no choice of held joints can follow the path");
    choice_ = "automatic (min sigma of A_n over the maneuver) " + scores;
  }
  solving_.clear();
  for (int j : free) {
    if (std::find(held_.begin(), held_.end(), j) == held_.end()) solving_.push_back(j);
  }
}

void UnoptimizedPlanner::Plan(const PlannerState& state, JointPlan* plan) {
  sigma_min_.Reset(state.time, setup_.sim_dt);
  PlanToNextStep(
      setup_, rollout_.get(), state,
      [this](const RolloutPoint& p) {
        Eigen::VectorXd qdd = Law(p, solving_, &an_);
        sigma_min_.Push(sigma_tracker_.Compute(an_));  // the diagnostic: JacobiSVD's to rounding
        return qdd;
      },
      plan);
}

std::vector<std::string> UnoptimizedPlanner::DiagnosticNames() const { return {"sigma_min"}; }

void UnoptimizedPlanner::Diagnostics(double t, std::vector<double>* values) const {
  values->assign(1, sigma_min_.At(t));
}

std::vector<std::pair<std::string, std::string>> UnoptimizedPlanner::Info() const {
  return {{"held_joints", fmt::format("{}", OneBased(held_))}, {"held_choice", choice_}};
}

}  // namespace basereact
