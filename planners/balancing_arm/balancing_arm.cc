#include "planners/balancing_arm/balancing_arm.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "core/errors.h"

namespace basereact {
namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

BalancingArmSettings BalancingArmSettings::Parse(Params& p, const CompensatedSettings& common) {
  BalancingArmSettings s;
  s.cancel = common.cancel;
  s.home_deg = p.Numbers("home_deg", {});
  s.home_weight = p.Number("home_weight", s.home_weight);
  if (!(s.home_weight >= 0)) p.Fail("home_weight", "must be >= 0");
  s.home_kp = p.Number("home_kp", s.home_kp);
  s.home_kd = p.Number("home_kd", s.home_kd);
  if (!(s.home_kp >= 0) || !(s.home_kd >= 0)) p.Fail("home_kp", "home_kp and home_kd must be >= 0");
  s.limit_margin = p.Number("limit_margin", s.limit_margin);
  if (!(s.limit_margin >= 0)) p.Fail("limit_margin", "must be >= 0");
  return s;
}

Eigen::VectorXd BalancingArmCompensator::DefaultHome(int n) {
  Eigen::VectorXd home(n);
  if (n == 3) {
    home << 0, 120, 60;  // folded, away from the straight singularity and the limits
  } else if (n == 7) {
    home << 0, 30, 0, 90, 30, 0, 0;
  } else {
    throw InputError(fmt::format("balancing-arm: no default home pose for a {}-joint counter-arm; "
                                 "give home_deg", n));
  }
  return home * kDeg;
}

void BalancingArmCompensator::Reset(const CompensatorSetup& setup) {
  setup_ = setup;
  const mjModel* m = setup.model;
  const ArmIndex& arm = *setup.arm;
  if (arm.n_aux() == 0 || !arm.thrusters.empty()) {
    throw InputError("balancing-arm needs a model with a counter-arm (models/*_balancing.xml)");
  }
  for (int i = 0; i < arm.n_aux(); ++i) {
    if (m->jnt_type[arm.aux_joints[i]] != mjJNT_HINGE) {
      throw InputError("balancing-arm: joint '" + arm.aux_names[i] + "' is not a hinge");
    }
  }
  if (settings_.home_deg.empty()) {
    home_ = DefaultHome(arm.n_aux());
  } else {
    if (static_cast<int>(settings_.home_deg.size()) != arm.n_aux()) {
      throw InputError(fmt::format("balancing-arm: home_deg needs {} angles", arm.n_aux()));
    }
    home_ = Eigen::Map<const Eigen::VectorXd>(settings_.home_deg.data(), arm.n_aux()) * kDeg;
  }
  for (int i = 0; i < arm.n_aux(); ++i) {
    const int j = arm.aux_joints[i];
    if (m->jnt_limited[j] && (home_(i) < m->jnt_range[2 * j] || home_(i) > m->jnt_range[2 * j + 1])) {
      throw InputError("balancing-arm: home pose of '" + arm.aux_names[i] + "' is outside its range");
    }
  }
  CancellationSettings cancel = settings_.cancel;
  cancel.pref_weight = settings_.home_weight;
  cancel.home_kp = settings_.home_kp;
  cancel.home_kd = settings_.home_kd;
  cancel.home = home_;
  canceller_.Reset(setup, cancel);
}

void BalancingArmCompensator::Command(const double* qpos, const double* qvel,
                                      const Eigen::VectorXd& qdd_arm, CompensatorCommand* out) {
  const mjModel* m = setup_.model;
  const ArmIndex& arm = *setup_.arm;
  canceller_.Solve(qpos, qvel, qdd_arm, out);

  // distance to the nearest joint limit; within the margin and moving closer: saturated
  limit_margin_ = std::numeric_limits<double>::infinity();
  home_dist_ = 0;
  for (int i = 0; i < arm.n_aux(); ++i) {
    const int j = arm.aux_joints[i];
    const double q = qpos[arm.aux_qpos[i]], v = qvel[arm.aux_dofs[i]];
    home_dist_ += (q - home_(i)) * (q - home_(i));
    if (!m->jnt_limited[j]) continue;
    double to_lo = q - m->jnt_range[2 * j], to_hi = m->jnt_range[2 * j + 1] - q;
    limit_margin_ = std::min({limit_margin_, to_lo, to_hi});
    if ((to_lo < settings_.limit_margin && v < 0) || (to_hi < settings_.limit_margin && v > 0)) {
      out->limit = arm.aux_names[i] + " near its joint limit";
    }
  }
  home_dist_ = std::sqrt(home_dist_);
}

void BalancingArmCompensator::Observe(double /*t*/, const Wrench& measured, bool saturated) {
  canceller_.Observe(measured, saturated);
}

std::vector<std::string> BalancingArmCompensator::DiagnosticNames() const {
  std::vector<std::string> names = {"arm2_limit_margin", "arm2_sigma_min", "arm2_home_dist"};
  for (const std::string& n : ReactionCanceller::CorrectionNames()) names.push_back(n);
  return names;
}

void BalancingArmCompensator::Diagnostics(std::vector<double>* values) const {
  values->assign({limit_margin_, canceller_.sigma_min(), home_dist_});
  canceller_.AppendCorrection(values);
}

std::vector<std::pair<std::string, std::string>> BalancingArmCompensator::Info() const {
  std::vector<double> deg(home_.data(), home_.data() + home_.size());
  for (double& d : deg) d /= kDeg;
  std::vector<std::pair<std::string, std::string>> info = {
      {"home_deg", fmt::format("{:.4g}", fmt::join(deg, ", "))},
      {"home_weight", fmt::format("{}", settings_.home_weight)}};
  for (auto& entry : canceller_.Info()) info.push_back(std::move(entry));
  return info;
}

}  // namespace basereact
