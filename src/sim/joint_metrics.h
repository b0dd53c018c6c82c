// What the arm's joints did over a run, for the summary (summary.json "joints"): how often each
// joint reversed, in its true motion and in its reference, and the largest step of the commanded
// torque from one control tick to the next (overall and at a replanning).
#ifndef BASEREACT_SIM_JOINT_METRICS_H_
#define BASEREACT_SIM_JOINT_METRICS_H_

#include <Eigen/Core>
#include <vector>

namespace basereact {

// Sign changes of a rate, with hysteresis: a reversal is counted when the rate, having last been
// beyond +threshold (or -threshold), goes beyond the opposite one; noise and rest within the band
// count nothing.
class ReversalCounter {
 public:
  // \param[in] n          joints
  // \param[in] threshold  the band's half-width (rad/s, > 0)
  ReversalCounter(int n, double threshold);
  // \param[in] rate  the joints' rates at this tick (dim n)
  void Add(const Eigen::VectorXd& rate);
  // reversals per joint so far
  const std::vector<int>& counts() const { return counts_; }

 private:
  double threshold_;
  std::vector<int> last_sign_;  // -1, +1, or 0 before the rate first left the band
  std::vector<int> counts_;
};

// The largest tick-to-tick change of the commanded torques.
class TorqueStepMeter {
 public:
  // \param[in] tau     the arm's commanded torques at this tick (dim n, N m)
  // \param[in] t       the tick's time (s)
  // \param[in] replan  whether a new plan started at this tick
  void Add(const Eigen::VectorXd& tau, double t, bool replan);
  double max_step() const { return max_step_; }                // N m; 0 before two ticks
  double max_step_t() const { return max_step_t_; }            // s
  double max_replan_step() const { return max_replan_step_; }  // N m, at replanning ticks only

 private:
  Eigen::VectorXd last_;
  double max_step_ = 0, max_step_t_ = 0, max_replan_step_ = 0;
};

}  // namespace basereact

#endif  // BASEREACT_SIM_JOINT_METRICS_H_
