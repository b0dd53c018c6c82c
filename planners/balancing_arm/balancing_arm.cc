#include "planners/balancing_arm/balancing_arm.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sys/errors.h"

namespace basereact {
namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

const SettingsDeclaration<BalancingArmSettings>& BalancingArmSettings::Declaration() {
  using S = BalancingArmSettings;
  static const SettingsDeclaration<S> declaration =
      SettingsDeclaration<S>("balancing-arm")
          .Include(&S::common, CompensatedSettings::Declaration())
          .Numbers("home_deg", &S::home_deg, "deg",
                   "ARM2's home pose, one angle per counter-arm joint; [] = the default for its "
                   "joints")
          .Default("model-dependent: [0, 120, 60] (3 joints), [0, 30, 0, 90, 30, 0, 0] (7 joints)")
          .Number("home_weight", &S::home_weight, AtLeast(0), "relative",
                  "weight of the return to home, relative to the cancellation")
          .Number("home_kp", &S::home_kp, AtLeast(0), "1/s^2", "home preference stiffness")
          .Number("home_kd", &S::home_kd, AtLeast(0), "1/s", "home preference damping")
          .Number("limit_margin", &S::limit_margin, AtLeast(0), "rad",
                  "a joint this close to a range end counts as saturated");
  return declaration;
}

Eigen::VectorXd BalancingArmCompensator::DefaultHome(int n) {
  Eigen::VectorXd home(n);
  if (n == 3) {
    home << 0, 120, 60;  // folded, away from the straight singularity and the limits
  } else if (n == 7) {
    home << 0, 30, 0, 90, 30, 0, 0;
  } else {
    throw InputError(
        fmt::format("balancing-arm: no default home pose for a {}-joint counter-arm; "
                    "give home_deg",
                    n));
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
    if (m->jnt_limited[j] &&
        (home_(i) < m->jnt_range[2 * j] || home_(i) > m->jnt_range[2 * j + 1])) {
      throw InputError("balancing-arm: home pose of '" + arm.aux_names[i] +
                       "' is outside its range");
    }
  }
  CancellationSettings cancel = settings_.common.cancel;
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
