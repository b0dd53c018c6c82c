// Planner `rns`: the analytic local optimum at every control tick, stabilized.
//
// At fixed (q, qd) the base wrench is affine in the arm accelerations, w = B qdd + w0
// (reaction_model.h), and the path constraint is linear, A qdd = b with b = xdd_cmd - h
// (rollout.h). Writing the free joints' accelerations as qdd = A^+ b + N z, with N an
// orthonormal basis of the null space of A (the self-motion directions; on a mounted base,
// where B N = 0 the motion is reactionless: the reaction null space), each tick solves
//
//   min_z  |W^1/2 (B (A^+ b + N z) + w0)|^2 + lambda(t) |z + k N^T qd|^2,
//   W = diag(w_force I3, w_moment I3),
//
// a small least-squares problem: (N^T B^T W B N + lambda I) z = -N^T B^T W (B A^+ b + w0)
// - lambda k N^T qd. The second term is the stabilizer: it pulls the self-motion acceleration z
// toward damping the self-motion velocity N^T qd at rate k. In the rest phase, the last
// `rest_fraction` of the maneuver, lambda(t) = damping (1 + rest_boost ramp(t)) with ramp a smooth
// step from 0 to 1, and k(t) >= rest_rate / (T - t), the rate that stops the self-motion at the
// end T: the redundant motion is brought to rest by the end. damping = 0 is the pure instantaneous
// optimum, which is short-sighted: it holds G near zero early by building up self-motion that
// it must pay for later (docs/reproduction.md, "What the measurements say": `rns`).
//
// Closed loop at every tick: each plan is one simulation tick from the measured state. On a
// floating base A and B include the base's reaction through momentum (dynamics.h), so the path
// is followed in the inertial frame and the wrench minimized is the one on the base body.
#ifndef BASEREACT_PLANNERS_RNS_RNS_H_
#define BASEREACT_PLANNERS_RNS_RNS_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/planner.h"
#include "model/rollout.h"
#include "settings/settings.h"

namespace basereact {

// The keys of [planners.rns], one field each. What each means, its unit and range: its entry in
// Declaration() (rns.cc), listed in docs/settings.md; the symbols are the ones above.
struct RnsSettings {
  double damping = 1.0;        // lambda outside the rest phase, N^2 s^4 / rad^2
  double gain = 3.0;           // k, 1/s
  double rest_fraction = 0.2;  // of the maneuver, at its end
  double rest_boost = 10.0;    // lambda -> damping (1 + rest_boost) at T
  double rest_rate = 2.0;      // k >= rest_rate / (T - t) in the rest phase

  static const SettingsDeclaration<RnsSettings>& Declaration();
};

class RnsPlanner : public Planner {
 public:
  explicit RnsPlanner(RnsSettings settings) : settings_(settings) {}

  void Reset(const PlannerSetup& setup) override;
  void Plan(const PlannerState& state, JointPlan* plan) override;
  std::vector<std::string> DiagnosticNames() const override;
  void Diagnostics(double t, std::vector<double>* values) const override;
  std::vector<std::pair<std::string, std::string>> Info() const override;

  // lambda(t) and k(t).
  double Weight(double t) const;
  double Gain(double t) const;

  // true: the path constraint's A^+ b and null space from Eigen's JacobiSVD at every tick, as
  // before the QR path existed (bit for bit); false (default): from a QR of A^T, cheaper, equal
  // to rounding (the SVD still where A may be rank deficient). `global` keeps its rns warm start
  // on the SVD so that its search's iterates do not change; tests/planners/rns_qr_test.cc compares
  // them. The same flag keeps, on a floating base, the reaction model's w0 from its own force
  // recursion (false: from the drift's and the base's g, to rounding; reaction_model.h).
  void set_exact_svd(bool exact) { exact_svd_ = exact; }

 private:
  Eigen::VectorXd Law(const RolloutPoint& point);

  RnsSettings settings_;
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
  std::vector<int> free_;
  Eigen::VectorXd qpos_, qvel_;  // Plan's copy of the measured state (the rollout advances it)
  double self_motion_speed_ = 0, predicted_cost_ = 0;
  bool exact_svd_ = false;
};

}  // namespace basereact

#endif  // BASEREACT_PLANNERS_RNS_RNS_H_
