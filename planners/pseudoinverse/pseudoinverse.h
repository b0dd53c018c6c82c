/// \file
/// Planner `pseudoinverse`: minimum-norm joint motion, the choice of a user without reaction
/// control. Moore-Penrose at the acceleration level over the free (unlocked) joints:
///   qdd = A^+ (xdd_cmd - h) - null_damping (I - A^+ A) qd,
/// with A, h the task acceleration model (rows x n; base eliminated on a floating base) and
/// xdd_cmd the path acceleration with feedback. The second term damps self-motion, the null-space
/// velocity that pure acceleration-level resolution lets drift; null_damping = 0 is the pure
/// minimum-norm acceleration. Plans one paper planner step at a time from the measured state.
#ifndef BASEREACT_PLANNERS_PSEUDOINVERSE_PSEUDOINVERSE_H_
#define BASEREACT_PLANNERS_PSEUDOINVERSE_PSEUDOINVERSE_H_

#include <memory>
#include <string>
#include <vector>

#include "model/planner.h"
#include "model/rollout.h"
#include "model/sigma_min.h"
#include "settings/settings.h"

namespace basereact {

/// The settings of `pseudoinverse` ([planners.pseudoinverse]).
struct PseudoinverseSettings {
  double null_damping = 20;  ///< 1/s

  /// Their declaration (keys, ranges, units, docs).
  /// \return the declaration, a static object valid for the process
  static const SettingsDeclaration<PseudoinverseSettings>& Declaration();
};

/// The law above for one rollout point: accelerations of all n arm joints (zero off `free`);
/// *sigma_min, when given, receives the smallest singular value of the free task matrix.
/// \param[in] point  the rollout point (task model A: rows x n, h, xdd_cmd: rows)
/// \param[in] free  0-based indices of the free arm joints (dim f)
/// \param[in] null_damping  self-motion damping (1/s)
/// \param[out] sigma_min  smallest singular value of the free task matrix (m/rad), or null
/// \return qdd (dim n, rad/s^2)
Eigen::VectorXd MinimumNormAcceleration(const RolloutPoint& point, const std::vector<int>& free,
                                        double null_damping, double* sigma_min = nullptr);

/// The planner `pseudoinverse` (the law above).
class PseudoinversePlanner : public Planner {
 public:
  /// \param[in] settings  its parsed settings
  explicit PseudoinversePlanner(PseudoinverseSettings settings) : settings_(settings) {}

  void Reset(const PlannerSetup& setup) override;
  void Plan(const PlannerState& state, JointPlan* plan) override;
  std::vector<std::string> DiagnosticNames() const override;
  void Diagnostics(double t, std::vector<double>* values) const override;

 private:
  Eigen::VectorXd Law(const RolloutPoint& point);

  PseudoinverseSettings settings_;
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
  std::vector<int> free_;
  KnotSeries sigma_min_;           ///< smallest singular value of the inverted matrix, per knot
  SigmaMinTracker sigma_tracker_;  ///< computes it tick by tick
};

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_PSEUDOINVERSE_PSEUDOINVERSE_H_
