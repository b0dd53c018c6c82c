#include "io/run_log.h"

#include <cerrno>
#include <cstring>

#include <fmt/compile.h>
#include <fmt/format.h>
#include <cmath>
#include <fstream>

#include "model/reaction.h"
#include "station/microgravity_limits.h"
#include "station/station.h"
#include "sys/errors.h"

namespace basereact {

std::vector<std::string> LogColumns(const ArmIndex& arm,
                                    const std::vector<std::string>& diagnostics, const mjModel* m,
                                    const std::vector<std::string>& compensator_diagnostics,
                                    bool sensed) {
  std::vector<std::string> c = {"t"};
  for (const char* prefix : {"q_", "qd_", "qdd_"}) {
    for (const std::string& n : arm.names) c.push_back(prefix + n);
    for (const std::string& n : arm.aux_names) c.push_back(prefix + n);  // devices, arm 2
  }
  const char* const wrench[] = {"fx", "fy", "fz", "mx", "my", "mz"};
  for (const char* n : wrench) c.push_back(n);
  if (sensed) {
    for (const char* n : wrench) c.push_back(std::string("sensed_") + n);
  }
  if (arm.compensated()) {
    for (const char* n : wrench) c.push_back(std::string("arm_") + n);
  }
  if (arm.floating) {
    for (const char* n : {"base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz", "base_ax",
                          "base_ay", "base_az", "base_alx", "base_aly", "base_alz"}) {
      c.push_back(n);
    }
  }
  for (const char* n :
       {"ee_x", "ee_y", "ee_z", "ee_ref_x", "ee_ref_y", "ee_ref_z", "ee_ax", "ee_ay", "ee_az",
        "ee_ref_ax", "ee_ref_ay", "ee_ref_az", "path_err", "ori_err", "cost"}) {
    c.push_back(n);
  }
  // diagnostics: the run loop's, then the planner's
  for (const std::string& n : arm.names) c.push_back("qref_" + n);
  c.push_back("step_end");
  if (arm.compensated()) {
    auto actuator = [&](int a) {
      return "u_" + (m ? ObjectName(m, mjOBJ_ACTUATOR, a) : "actuator" + std::to_string(a));
    };
    for (int a : arm.aux_actuators) c.push_back(actuator(a));
    for (int a : arm.thrusters) c.push_back(actuator(a));
    c.push_back("saturated");
  }
  for (const std::string& n : diagnostics) c.push_back(n);
  for (const std::string& n : compensator_diagnostics) c.push_back(n);
  if (m) {  // station base: the accelerometer sites, µg
    for (const StationAccelerometer& a : StationAccelerometers(m)) {
      for (const char* axis : {"ax", "ay", "az"}) c.push_back(a.site + "_" + axis + "_ug");
    }
  }
  return c;
}

CsvLog::CsvLog(std::filesystem::path path, LogSchedule schedule)
    : path_(std::move(path)), schedule_(schedule) {}

CsvLog::~CsvLog() {
  Stop();
  if (file_) std::fclose(file_);
}

void CsvLog::OnStart(const RunInfo& info) {
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw InputError(path_.string() + ": cannot write");
  std::vector<std::string> columns =
      LogColumns(*info.arm, info.diagnostic_names, info.setup->model,
                 info.compensator_diagnostic_names, info.setup->realism != nullptr);
  accelerometers_.clear();
  for (const StationAccelerometer& a : StationAccelerometers(info.setup->model)) {
    accelerometers_.push_back(a.adr);
  }
  const std::string header = fmt::format("{}\n", fmt::join(columns, ","));
  if (std::fputs(header.c_str(), file_) < 0 || std::fflush(file_) != 0) Fail(std::strerror(errno));
  done_ = false;
  writer_ = std::thread(&CsvLog::Writer, this);
}

void CsvLog::WriteRow(const Sample& s) {
  // the row's numbers, in LogColumns order
  std::vector<double> row;
  row.reserve(128);
  auto add = [&row](double v) { row.push_back(v); };
  auto add_vec = [&](const auto& v) {
    for (int i = 0; i < static_cast<int>(v.size()); ++i) add(v[i]);
  };
  add(s.t);
  add_vec(s.q);
  add_vec(s.aux_q);
  add_vec(s.qd);
  add_vec(s.aux_qd);
  add_vec(s.qdd);
  add_vec(s.aux_qdd);
  add_vec(s.reaction.force);
  add_vec(s.reaction.moment);
  if (s.sensed) {
    add_vec(s.sensed_reaction.force);
    add_vec(s.sensed_reaction.moment);
  }
  if (s.compensated) {
    add_vec(s.arm_reaction.force);
    add_vec(s.arm_reaction.moment);
  }
  if (s.floating) {
    add_vec(s.base.displacement);
    add_vec(s.base.rotation);
    add_vec(s.base.lin_acc);
    add_vec(s.base.ang_acc);
  }
  add_vec(s.ee);
  add_vec(s.ee_ref);
  add_vec(s.ee_acc);
  add_vec(s.ee_ref_acc);
  add(s.path_err);
  add(s.ori_err);
  add(s.cost);
  add_vec(s.q_ref);
  add(s.step_end);
  if (s.compensated) {
    add_vec(s.aux_ctrl);
    add_vec(s.thrust);
    add(s.saturated ? 1 : 0);
  }
  add_vec(s.diagnostics);
  add_vec(s.compensator_diagnostics);
  for (int adr : accelerometers_) {
    for (int k = 0; k < 3; ++k) add(s.data->sensordata[adr + k] / kMicroG);
  }

  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kMaxQueued; });
  queue_.push_back(std::move(row));
  // wake the writer once per batch, not per row (each wake is a system call)
  if (queue_.size() >= static_cast<size_t>(kFlushRows)) changed_.notify_all();
}

void CsvLog::Writer() {
  std::string text;  // formatted rows not yet written
  int rows = 0;
  char buffer[32];  // the longest shortest-round-trip double is 24 characters
  bool failed = false;
  auto write = [&] {
    // whole rows in one write, so the file always ends with a complete row; after an error,
    // nothing more (the rows on disk stay whole)
    if (text.empty() || failed) return;
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
      failed = true;
      Fail(std::strerror(errno));
    }
    text.clear();
    rows = 0;
  };
  for (;;) {
    std::deque<std::vector<double>> batch;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock,
                    [&] { return queue_.size() >= static_cast<size_t>(kFlushRows) || done_; });
      if (queue_.empty()) break;  // done, and everything taken
      batch.swap(queue_);
      changed_.notify_all();
    }
    for (const std::vector<double>& row : batch) {
      for (size_t i = 0; i < row.size(); ++i) {
        if (i) text += ',';
        char* end = fmt::format_to(buffer, FMT_COMPILE("{}"), row[i]);  // compiled format
        text.append(buffer, end);
      }
      text += '\n';
      if (++rows >= kFlushRows) write();
    }
  }
  write();
}

void CsvLog::Stop() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    changed_.notify_all();
  }
  writer_.join();
}

void CsvLog::OnSample(const Sample& sample) {
  last_written_ = schedule_.Logged(sample.tick);
  if (last_written_) {
    WriteRow(sample);
  } else {
    last_ = sample;  // kept for OnFinish: the last sample is always logged
  }
  ++count_;
}

void CsvLog::OnFinish(const RunResult& /*result*/) {
  if (count_ > 0 && !last_written_) WriteRow(last_);
  Stop();  // every row is on disk
  if (file_ && std::fclose(file_) != 0) Fail(std::strerror(errno));
  file_ = nullptr;
}

void CsvLog::Fail(const std::string& what) {
  std::lock_guard<std::mutex> lock(error_mutex_);
  if (error_.empty()) error_ = path_.filename().string() + ": write failed: " + what;
}

std::string CsvLog::error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return error_;
}

void SummaryStats::Channel::Add(double v, double dt, bool first) {
  if (first) {
    min = max = v;
  } else {
    abs_integral += 0.5 * dt * (std::abs(v) + std::abs(last));
  }
  peak_abs = std::max(peak_abs, std::abs(v));
  min = std::min(min, v);
  max = std::max(max, v);
  last = v;
}

void SummaryStats::OnStart(const RunInfo& info) {
  const ArmIndex& arm = *info.arm;
  compensated_ = arm.compensated();
  w_force_ = info.setup->planner.w_force;
  w_moment_ = info.setup->planner.w_moment;
  if (!compensated_) return;
  const mjModel* m = info.setup->model;
  for (const std::string& n : arm.aux_names) {
    aux_q_.push_back({n});
    aux_qd_.push_back({n});
  }
  for (int a : arm.aux_actuators) aux_ctrl_.push_back({ObjectName(m, mjOBJ_ACTUATOR, a)});
  for (int a : arm.thrusters) thrust_.push_back({ObjectName(m, mjOBJ_ACTUATOR, a)});
  for (const std::string& n : info.compensator_diagnostic_names) diagnostics_.push_back({n});
}

// A linear hold's tick (never compensated): what the reaction adds to the integrals and peaks.
void SummaryStats::OnHoldTick(const HoldTick& h) { AddReaction(h.t, h.reaction, h.cost); }

// The instant's base reaction: the cost integral (trapezoidal in time), its peak, the force's and
// moment's peaks and sums of squares; counts the instant.
void SummaryStats::AddReaction(double t, const Wrench& reaction, double cost) {
  const double f = reaction.force.norm(), m = reaction.moment.norm();
  if (samples_ == 0) {
    t_first_ = t;
  } else {
    cost_integral_ += 0.5 * (t - t_last_) * (cost + cost_last_);
  }
  ++samples_;
  t_last_ = t;
  cost_last_ = cost;
  peak_force_ = std::max(peak_force_, f);
  peak_moment_ = std::max(peak_moment_, m);
  sum_f2_ += f * f;
  sum_m2_ += m * m;
  if (cost > peak_cost_) {
    peak_cost_ = cost;
    t_peak_cost_ = t;
  }
}

void SummaryStats::OnSample(const Sample& s) {
  // the compensated channels first: they integrate over the same dt, before AddReaction counts s
  const double dt = samples_ == 0 ? 0 : s.t - t_last_;
  if (compensated_) {
    double arm_cost = ReactionCost(s.arm_reaction, w_force_, w_moment_);
    if (samples_ > 0) arm_cost_integral_ += 0.5 * dt * (arm_cost + arm_cost_last_);
    arm_cost_last_ = arm_cost;
    arm_peak_force_ = std::max(arm_peak_force_, s.arm_reaction.force.norm());
    arm_peak_moment_ = std::max(arm_peak_moment_, s.arm_reaction.moment.norm());
    const bool first = samples_ == 0;
    for (size_t i = 0; i < aux_q_.size(); ++i) {
      aux_q_[i].Add(s.aux_q(i), dt, first);
      aux_qd_[i].Add(s.aux_qd(i), dt, first);
      aux_ctrl_[i].Add(s.aux_ctrl(i), dt, first);
    }
    for (size_t i = 0; i < thrust_.size(); ++i) thrust_[i].Add(s.thrust(i), dt, first);
    for (size_t i = 0; i < diagnostics_.size() && i < s.compensator_diagnostics.size(); ++i) {
      diagnostics_[i].Add(s.compensator_diagnostics[i], dt, first);
    }
  }
  AddReaction(s.t, s.reaction, s.cost);
  if (s.step_end > 0) cost_step_sum_ += s.cost;
  max_path_err_ = std::max(max_path_err_, s.path_err);
  max_ori_err_ = std::max(max_ori_err_, s.ori_err);
  final_path_err_ = s.path_err;
  final_ori_err_ = s.ori_err;
  final_joint_speed_ = s.qd.size() ? s.qd.cwiseAbs().maxCoeff() : 0.0;
  floating_ = s.floating;
  if (s.floating) {
    max_base_disp_ = std::max(max_base_disp_, s.base.displacement.norm());
    max_base_rot_ = std::max(max_base_rot_, s.base.rotation.norm());
    peak_base_acc_ = std::max(peak_base_acc_, s.base.lin_acc.norm());
    peak_base_alpha_ = std::max(peak_base_alpha_, s.base.ang_acc.norm());
  }
}

namespace {

// The arm's joints: reversals, the commanded torque's steps, the joint law (sim/runner.h).
nlohmann::json JointsJson(const RunResult& r) {
  nlohmann::json joints = {{"reversals", r.reversals},
                           {"planned_reversals", r.planned_reversals},
                           {"reversal_band_rad_s", kReversalBand},
                           {"max_torque_step_nm", r.max_torque_step},
                           {"max_torque_step_t", r.max_torque_step_t},
                           {"max_replan_torque_step_nm", r.max_replan_torque_step},
                           {"control", r.joint_control}};
  if (!r.nominal_friction.empty()) {
    joints["servo_rate_cutoff_rad_s"] = r.servo_rate_cutoff;
    joints["servo_observer_cutoff_rad_s"] = r.servo_observer_cutoff;
    joints["servo_natural_rad_s"] = r.servo_natural;
    joints["nominal_friction_nm"] = r.nominal_friction;
    joints["nominal_damping_nms"] = r.nominal_damping;
  }
  return joints;
}

}  // namespace

nlohmann::json SummaryStats::ToJson() const {
  nlohmann::json j;
  double n = std::max<long>(samples_, 1);
  j["duration_s"] = t_last_ - t_first_;
  j["samples"] = samples_;
  j["peak_force"] = peak_force_;
  j["peak_moment"] = peak_moment_;
  j["rms_force"] = std::sqrt(sum_f2_ / n);
  j["rms_moment"] = std::sqrt(sum_m2_ / n);
  j["peak_cost"] = peak_cost_;
  j["t_peak_cost"] = t_peak_cost_;
  j["cost_integral"] = cost_integral_;
  j["cost_step_sum"] = cost_step_sum_;
  j["max_path_err"] = max_path_err_;
  j["max_ori_err"] = max_ori_err_;
  j["final_path_err"] = final_path_err_;
  j["final_ori_err"] = final_ori_err_;
  j["final_joint_speed"] = final_joint_speed_;
  if (floating_) {
    j["base_max_displacement"] = max_base_disp_;
    j["base_max_rotation"] = max_base_rot_;
    j["base_peak_lin_acc"] = peak_base_acc_;
    j["base_peak_ang_acc"] = peak_base_alpha_;
  }
  if (compensated_) {
    // what the compensator cancelled, and what it cost
    j["arm_peak_force"] = arm_peak_force_;
    j["arm_peak_moment"] = arm_peak_moment_;
    j["arm_cost_integral"] = arm_cost_integral_;
    nlohmann::json joints = nlohmann::json::object(), thrusters = nlohmann::json::object();
    for (size_t i = 0; i < aux_q_.size(); ++i) {
      joints[aux_q_[i].name] = {{"peak_abs_q", aux_q_[i].peak_abs},
                                {"final_q", aux_q_[i].last},
                                {"peak_abs_qd", aux_qd_[i].peak_abs},
                                {"final_qd", aux_qd_[i].last},
                                {"motor", aux_ctrl_[i].name},
                                {"peak_abs_ctrl", aux_ctrl_[i].peak_abs},
                                {"ctrl_abs_integral", aux_ctrl_[i].abs_integral}};
    }
    double impulse = 0;
    for (const Channel& c : thrust_) {
      thrusters[c.name] = {{"peak_abs_ctrl", c.peak_abs}, {"impulse", c.abs_integral}};
      impulse += c.abs_integral;
    }
    j["device_joints"] = joints;
    if (!thrust_.empty()) {
      j["thrusters"] = thrusters;
      j["thruster_impulse"] = impulse;
    }
    nlohmann::json diag = nlohmann::json::object();
    for (const Channel& c : diagnostics_) {
      diag[c.name] = {{"min", c.min}, {"max", c.max}, {"peak_abs", c.peak_abs}, {"final", c.last}};
    }
    j["compensator_diagnostics"] = diag;
    j["saturation"] = {{"ticks", result_.saturated_ticks},
                       {"first_t", result_.first_saturation_t},
                       {"first", result_.first_saturation}};
  }
  j["joints"] = JointsJson(result_);
  j["plan_calls"] = result_.plan_calls;
  j["plan_time_per_step_us"] =
      result_.plan_calls ? 1e6 * result_.plan_wall_s / result_.plan_calls : 0.0;
  j["plan_reset_ms"] = 1e3 * result_.reset_wall_s;
  j["sim_steps"] = result_.sim_steps;
  j["sim_steps_per_s"] = result_.wall_s > 0 ? result_.sim_steps / result_.wall_s : 0.0;
  // the simulation loop alone: stepping, control, measurement and observers, planning excluded
  j["loop_steps_per_s"] = result_.loop_wall_s > 0 ? result_.sim_steps / result_.loop_wall_s : 0.0;
  j["wall_s"] = result_.wall_s;
  // planning cost in mj_steps of this machine, measured in the same process (RunResult)
  j["mj_step_us"] = result_.mj_step_us;
  j["plan_cost_steps_per_tick"] = result_.plan_cost_steps_per_tick;
  j["loop_cost_steps"] = result_.loop_cost_steps;
  // the same work counted, not timed: rollout ticks of planning per maneuver tick
  j["plan_rollout_ticks_per_tick"] = result_.plan_rollout_ticks_per_tick;
  return j;
}

}  // namespace basereact
