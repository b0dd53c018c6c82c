// Run outputs, as observers of the run loop: DIR/log.csv (a row per logged instant) and
// DIR/summary.json (written atomically at the end). Formats: docs/outputs.md.
#ifndef BASEREACT_IO_RUN_LOG_H_
#define BASEREACT_IO_RUN_LOG_H_

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/runner.h"

namespace basereact {

// Column names of log.csv for a model, in order (docs/outputs.md, log.csv). `m` names the actuators
// of compensated models (may be null otherwise); `sensed`: a run under realism (the sensed_*
// reaction after the true one).
std::vector<std::string> LogColumns(const ArmIndex& arm,
                                    const std::vector<std::string>& diagnostics,
                                    const mjModel* m = nullptr,
                                    const std::vector<std::string>& compensator_diagnostics = {},
                                    bool sensed = false);

// Writes log.csv: the samples of the ticks `schedule` keeps, and always the last. The run loop only
// gathers each row's numbers; a writer thread formats them (shortest round-trip form) and writes
// whole rows in batches of kFlushRows (and at the end), so the file always ends with a complete row
// and a crash or a kill loses only the rows not yet written (normally under kFlushRows; up to about
// 2 kMaxQueued when the writer falls behind). A write error (a full disk) stops the writing and
// is kept for error(). OnFinish returns when every row is on disk.
class CsvLog : public RunObserver {
 public:
  CsvLog(std::filesystem::path path, LogSchedule schedule);
  ~CsvLog() override;
  void OnStart(const RunInfo& info) override;
  void OnSample(const Sample& sample) override;
  void OnFinish(const RunResult& result) override;

  // The first write error ("log.csv: write failed: No space left on device"), or empty.
  std::string error() const;

 private:
  static constexpr int kFlushRows = 50;
  static constexpr size_t kMaxQueued = 4096;  // rows; the run loop waits beyond this
  void WriteRow(const Sample& sample);
  void Writer();
  void Stop();
  std::filesystem::path path_;
  LogSchedule schedule_;
  std::vector<int> accelerometers_;  // station base: sensordata addresses of its accelerometers
  std::FILE* file_ = nullptr;
  long count_ = 0;
  bool last_written_ = false;
  Sample last_;
  // rows gathered by the run loop, formatted and written by the writer thread
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<double>> queue_;
  bool done_ = false;
  mutable std::mutex error_mutex_;
  std::string error_;
  void Fail(const std::string& what);
};

// Accumulates the run's statistics of the measured base reaction and tracking.
class SummaryStats : public RunObserver {
 public:
  void OnStart(const RunInfo& info) override;
  void OnSample(const Sample& sample) override;
  // A linear hold's tick: the reaction's integrals and peaks (the rest needs a full Sample).
  void OnHoldTick(const HoldTick& tick) override;
  void OnFinish(const RunResult& result) override { result_ = result; }

  // Summary fields (docs/outputs.md, summary.json) that the samples determine.
  nlohmann::json ToJson() const;
  const RunResult& result() const { return result_; }
  double peak_force() const { return peak_force_; }
  double peak_moment() const { return peak_moment_; }
  double cost_integral() const { return cost_integral_; }
  double cost_step_sum() const { return cost_step_sum_; }
  double max_path_err() const { return max_path_err_; }
  double max_ori_err() const { return max_ori_err_; }
  double final_joint_speed() const { return final_joint_speed_; }
  // compensated strategies: the arm's own reaction, which the compensator cancels
  double arm_cost_integral() const { return arm_cost_integral_; }
  double arm_peak_force() const { return arm_peak_force_; }
  double arm_peak_moment() const { return arm_peak_moment_; }

 private:
  long samples_ = 0;
  double t_first_ = 0, t_last_ = 0, cost_last_ = 0;
  double peak_force_ = 0, peak_moment_ = 0, sum_f2_ = 0, sum_m2_ = 0;
  double cost_integral_ = 0, cost_step_sum_ = 0, peak_cost_ = 0, t_peak_cost_ = 0;
  double max_path_err_ = 0, max_ori_err_ = 0, final_joint_speed_ = 0, final_path_err_ = 0,
         final_ori_err_ = 0;
  double max_base_disp_ = 0, max_base_rot_ = 0, peak_base_acc_ = 0, peak_base_alpha_ = 0;
  bool floating_ = false;
  RunResult result_;
  void AddReaction(double t, const Wrench& reaction, double cost);

  // compensated strategies: devices' effort and state (docs/outputs.md, summary.json)
  struct Channel {
    std::string name;
    double peak_abs = 0, abs_integral = 0, last = 0, min = 0, max = 0;  // last: the final value
    void Add(double v, double dt, bool first);
  };
  bool compensated_ = false;
  double w_force_ = 1, w_moment_ = 1;
  double arm_cost_integral_ = 0, arm_cost_last_ = 0, arm_peak_force_ = 0, arm_peak_moment_ = 0;
  std::vector<Channel> aux_q_, aux_qd_, aux_ctrl_, thrust_, diagnostics_;
};

}  // namespace basereact

#endif  // BASEREACT_IO_RUN_LOG_H_
