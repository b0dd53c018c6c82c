#include "render/replay.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>

#include "model/rotation.h"
#include "sys/errors.h"

namespace basereact {
namespace fs = std::filesystem;

RunReplay RunReplay::Load(const fs::path& dir) {
  RunReplay run;
  for (const char* file : {"model.xml", "log.csv", "summary.json"}) {
    if (!fs::exists(dir / file)) {
      throw InputError((dir / file).string() + ": not found (is " + dir.string() +
                       " a run directory?)");
    }
  }
  run.model_ = LoadModel(dir / "model.xml");
  run.log_ = ReadRunLog(dir / "log.csv");
  if (run.log_.rows.empty()) throw InputError((dir / "log.csv").string() + ": no rows");
  nlohmann::json summary;
  try {
    std::ifstream in(dir / "summary.json");
    summary = nlohmann::json::parse(in);
    run.maneuver_time_ = summary.at("maneuver_time").get<double>();
    run.label_ = fmt::format("{} {} {}", summary.at("scenario").get<std::string>(),
                             summary.at("planner").get<std::string>(),
                             summary.at("base").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError((dir / "summary.json").string() + ": " + e.what());
  }

  // where each joint's coordinate is logged
  const mjModel* m = run.model_.get();
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    if (type == mjJNT_FREE) {
      run.free_qpos_ = m->jnt_qposadr[j];
      run.base_column_ = run.log_.Require("base_x");
      int offset = 0;
      for (const char* c : {"base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz"}) {
        if (run.log_.Require(c) != run.base_column_ + offset++) {
          throw InputError(run.log_.path.string() + ": columns base_x .. base_rz are not in order");
        }
      }
    } else if (type == mjJNT_HINGE || type == mjJNT_SLIDE) {
      run.joint_columns_.emplace_back(m->jnt_qposadr[j],
                                      run.log_.Require("q_" + ObjectName(m, mjOBJ_JOINT, j)));
    } else {
      throw InputError((dir / "model.xml").string() +
                       ": ball joints cannot be replayed from log.csv");
    }
  }
  run.ee_ref_column_ = run.log_.Require("ee_ref_x");
  if (run.log_.Require("ee_ref_z") != run.ee_ref_column_ + 2) {
    throw InputError(run.log_.path.string() + ": columns ee_ref_x .. ee_ref_z are not in order");
  }
  return run;
}

int RunReplay::RowAt(double t) const {
  const int c = 0;  // t, the first column, increases
  auto it = std::lower_bound(log_.rows.begin(), log_.rows.end(), t,
                             [&](const std::vector<double>& r, double v) { return r[c] < v; });
  if (it == log_.rows.end()) return static_cast<int>(log_.rows.size()) - 1;
  int i = static_cast<int>(it - log_.rows.begin());
  if (i > 0 && t - log_.rows[i - 1][c] < (*it)[c] - t) --i;
  return i;
}

void RunReplay::SetState(int row, mjData* d) const {
  const mjModel* m = model_.get();
  const std::vector<double>& r = log_.rows.at(row);
  std::copy(m->qpos0, m->qpos0 + m->nq, d->qpos);
  std::fill(d->qvel, d->qvel + m->nv, 0.0);
  d->time = r[0];
  for (const auto& [adr, column] : joint_columns_) d->qpos[adr] = r[column];
  if (free_qpos_ >= 0) {
    // initial pose (qpos0) composed with the logged displacement and rotation
    const double* q0 = m->qpos0 + free_qpos_;
    Eigen::Quaterniond quat0(q0[3], q0[4], q0[5], q0[6]);
    Eigen::Vector3d rotation(r[base_column_ + 3], r[base_column_ + 4], r[base_column_ + 5]);
    Eigen::Quaterniond quat(ExpSO3(rotation) * quat0.normalized().toRotationMatrix());
    for (int i = 0; i < 3; ++i) d->qpos[free_qpos_ + i] = q0[i] + r[base_column_ + i];
    d->qpos[free_qpos_ + 3] = quat.w();
    d->qpos[free_qpos_ + 4] = quat.x();
    d->qpos[free_qpos_ + 5] = quat.y();
    d->qpos[free_qpos_ + 6] = quat.z();
  }
}

std::vector<Eigen::Vector3d> RunReplay::DesiredPath() const {
  std::vector<Eigen::Vector3d> points;
  for (const std::vector<double>& r : log_.rows) {
    if (r[0] > maneuver_time_ + 1e-9) break;
    points.emplace_back(r[ee_ref_column_], r[ee_ref_column_ + 1], r[ee_ref_column_ + 2]);
  }
  return points;
}

}  // namespace basereact
