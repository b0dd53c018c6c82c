// A past run loaded back for drawing: the model as run (DIR/model.xml) and its log, with the
// simulated state at any logged instant.
#ifndef BASEREACT_RENDER_REPLAY_H_
#define BASEREACT_RENDER_REPLAY_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/log_reader.h"
#include "model/model.h"

namespace basereact {

// A past run, loaded for drawing: the model as run and its log.
class RunReplay {
 public:
  // Loads DIR/model.xml, DIR/log.csv and DIR/summary.json (maneuver_time). Throws InputError
  // naming the missing file or column (every hinge/slide joint needs a q_<name> column, a free
  // base the base_x.. base_rz columns).
  static RunReplay Load(const std::filesystem::path& dir);

  const mjModel* model() const { return model_.get(); }
  const RunLog& log() const { return log_; }
  double maneuver_time() const { return maneuver_time_; }
  const std::string& label() const { return label_; }

  // The logged row nearest time t (s).
  int RowAt(double t) const;
  // Sets d->qpos (nq) and d->time to the state logged in `row`: joints from their q_ columns, a
  // free base from its logged displacement and rotation vector relative to its initial pose
  // (the model's qpos0). Velocities are zeroed; call mj_kinematics to use it.
  void SetState(int row, mjData* d) const;
  // The desired end-effector positions (m) logged over [0, maneuver_time].
  std::vector<Eigen::Vector3d> DesiredPath() const;

 private:
  ModelPtr model_;
  RunLog log_;
  double maneuver_time_ = 0;
  std::string label_;
  std::vector<std::pair<int, int>> joint_columns_;  // (qpos address, column)
  int free_qpos_ = -1;
  int base_column_ = -1;  // base_x; base_rx = +3
  int ee_ref_column_ = -1;
};

}  // namespace basereact

#endif  // BASEREACT_RENDER_REPLAY_H_
