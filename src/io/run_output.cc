#include "io/run_output.h"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "core/build_info.h"
#include "core/errors.h"
#include "core/model.h"
#include "io/run_log.h"

namespace basereact {

void WriteConvergence(const std::filesystem::path& file,
                      const std::vector<PlannerIteration>& iterations) {
  std::string text = "plan_time,stage,iteration,evals,cost,best_cost,gradient_norm,wall_s\n";
  for (const PlannerIteration& it : iterations) {
    text += fmt::format("{},{},{},{},{},{},{},{}\n", it.plan_time, it.stage, it.iteration, it.evals,
                        it.cost, it.best_cost, it.gradient_norm, it.wall_s);
  }
  WriteFileAtomically(file, text);
}

RunOutcome RunScenario(const Scenario& scenario, const std::filesystem::path& out,
                       const std::vector<RunObserver*>& extra_observers) {
  std::unique_ptr<PreparedRun> run = PrepareRun(scenario);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(out.string() + ": cannot create directory: " + ec.message());
  // nothing of an earlier run in this directory may pass for this one's
  for (const char* stale : {"summary.json", "convergence.csv"}) std::filesystem::remove(out / stale, ec);

  // the model exactly as run (MuJoCo copies the modified mjModel back) and the scenario
  char error[1024] = "";
  int saved = 0;
  MujocoGuarded("mj_saveLastXML", [&] {
    saved = mj_saveLastXML((out / "model.xml").c_str(), run->model.get(), error, sizeof(error));
  });
  if (!saved) throw RunError(std::string("saving model.xml: ") + error);
  std::ostringstream toml_text;
  toml_text << run->scenario.table << "\n";
  WriteFileAtomically(out / "scenario.toml", toml_text.str());

  // run with the log and the statistics observing
  CsvLog log(out / "log.csv", scenario.log_every);
  SummaryStats stats;
  std::vector<RunObserver*> observers = {&log, &stats};
  observers.insert(observers.end(), extra_observers.begin(), extra_observers.end());
  // optimizing planners' iterations, kept for convergence.csv
  std::vector<PlannerIteration> iterations;
  run->setup.planner.on_iteration = [&](const PlannerIteration& it) { iterations.push_back(it); };
  RunResult result;
  try {
    result = Run(run->setup, *run->planner, observers);
  } catch (const InputError&) {
    throw;  // bad input (exit 2): no summary
  } catch (const std::exception& e) {
    // a failure before the tick loop (a MuJoCo error at the initial state, a planner's Reset)
    result.ok = false;
    result.reason = e.what();
  }
  run->setup.planner.on_iteration = nullptr;
  if (!iterations.empty()) WriteConvergence(out / "convergence.csv", iterations);
  if (result.ok && !log.error().empty()) {
    result.ok = false;
    result.reason = log.error();
  }

  // summary.json
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["scenario_file"] = scenario.file.string();
  j["model"] = scenario.model.string();
  j["planner"] = scenario.planner;
  j["base"] = scenario.base;
  j["status"] = result.ok ? "ok" : (result.interrupted ? "interrupted" : "failed");
  if (!result.ok) j["reason"] = result.reason;
  j["mujoco_version"] = MujocoVersion();
  j["git_sha"] = GitSha();
  j["sim_dt"] = scenario.dt;
  j["integrator"] = scenario.integrator;
  j["plan_steps"] = scenario.plan_steps;
  j["w_force"] = scenario.w_force;
  j["w_moment"] = scenario.w_moment;
  j["maneuver_time"] = run->path->duration();
  j["path_distance"] = run->path->distance();
  j["path_angle"] = run->path->angle();
  j["path_c"] = run->path->profile().c();
  j["path_min_sigma"] = run->path_min_sigma;
  j["peak_linear_accel"] = run->path->PeakLinearAccel();
  j["peak_angular_accel"] = run->path->PeakAngularAccel();
  std::vector<double> q0_deg;
  for (int i = 0; i < run->q0.size(); ++i) q0_deg.push_back(run->q0(i) * 180.0 / M_PI);
  j["q0_deg"] = q0_deg;
  j["locked"] = scenario.locked;
  if (run->arm.floating) {
    j["base_mass"] = run->model->body_mass[run->arm.base_body];
    const double* I = run->model->body_inertia + 3 * run->arm.base_body;
    j["base_inertia"] = {I[0], I[1], I[2]};
  }
  nlohmann::json info = nlohmann::json::object();
  for (const auto& [key, value] : run->planner->Info()) info[key] = value;
  j["planner_info"] = info;
  if (scenario.compensated) {
    j["arm_planner"] = scenario.arm_planner;
    j["plan_model"] = scenario.plan_model.string();
    j["added_mass"] = AddedMass(run->model.get(), run->arm);
    nlohmann::json cinfo = nlohmann::json::object();
    for (const auto& [key, value] : run->compensator->Info()) cinfo[key] = value;
    j["compensator_info"] = cinfo;
  }
  j.update(stats.ToJson());
  WriteFileAtomically(out / "summary.json", j.dump(2) + "\n");

  RunOutcome outcome;
  outcome.ok = result.ok;
  outcome.interrupted = result.interrupted;
  outcome.reason = result.reason;
  outcome.summary = j;
  outcome.line = fmt::format(
      "{} {} {}: {} | T {:.3f} s | peak |F| {:.4g} N, |M| {:.4g} N m | int G {:.4g} | step-sum G "
      "{:.4g} | max path err {:.3g} m | {}",
      scenario.name, scenario.planner, scenario.base, result.ok ? "ok" : (result.interrupted ? "INTERRUPTED" : "FAILED"),
      run->path->duration(), stats.peak_force(), stats.peak_moment(), stats.cost_integral(),
      stats.cost_step_sum(), stats.max_path_err(), out.string());
  return outcome;
}

}  // namespace basereact
