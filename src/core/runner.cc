#include "core/runner.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <string>

#include "core/errors.h"
#include "core/interrupt.h"
#include "core/kinematics.h"
#include "core/model.h"
#include "core/rotation.h"

namespace basereact {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// MuJoCo's control callback is a process-wide function pointer; the run in progress on this
// thread is found through a thread-local pointer and only its own mjData is controlled.
struct ActiveControl {
  const mjData* data = nullptr;
  TrackingController* controller = nullptr;
  const JointPlan* plan = nullptr;
  std::optional<std::string> error;
};
thread_local ActiveControl* g_active = nullptr;

void ControlCallback(const mjModel* m, mjData* d) {
  if (!g_active || d != g_active->data) return;
  try {
    g_active->controller->Compute(d, *g_active->plan, d->ctrl);
  } catch (const std::exception& e) {
    // never unwind through MuJoCo's C frames: remember, poison ctrl, fail after the step
    if (!g_active->error) g_active->error = e.what();
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = std::nan("");
  }
}

// Installs the callback for one run and removes it when the run ends.
class ControlScope {
 public:
  explicit ControlScope(ActiveControl* active) : previous_(g_active) {
    g_active = active;
    mjcb_control = ControlCallback;
  }
  ~ControlScope() { g_active = previous_; }

 private:
  ActiveControl* previous_;
};

bool AllFinite(const mjtNum* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

// Throws RunError describing what went wrong at time t, if anything did.
void CheckState(const mjModel* m, const mjData* d, const ActiveControl& active, const char* when) {
  std::string where = std::string(" at t = ") + std::to_string(d->time) + " s (" + when + ")";
  if (active.error) throw RunError("controller failed" + where + ": " + *active.error);
  if (auto warnings = DescribeWarnings(d)) throw RunError("MuJoCo warning" + where + ": " + *warnings);
  if (!AllFinite(d->qpos, m->nq) || !AllFinite(d->qvel, m->nv) || !AllFinite(d->qacc, m->nv) ||
      !AllFinite(d->sensordata, m->nsensordata)) {
    throw RunError("non-finite state" + where);
  }
}

}  // namespace

void ToPlannerCoordinates(const mjModel* sim, const ArmIndex& sim_arm, const double* qpos,
                          const double* qvel, const mjModel* pm, const ArmIndex& plan_arm,
                          Eigen::VectorXd* plan_qpos, Eigen::VectorXd* plan_qvel) {
  if (sim == pm) {
    *plan_qpos = Eigen::Map<const Eigen::VectorXd>(qpos, sim->nq);
    *plan_qvel = Eigen::Map<const Eigen::VectorXd>(qvel, sim->nv);
    return;
  }
  *plan_qpos = Eigen::Map<const Eigen::VectorXd>(pm->qpos0, pm->nq);
  *plan_qvel = Eigen::VectorXd::Zero(pm->nv);
  for (int i = 0; i < plan_arm.n(); ++i) {
    (*plan_qpos)(plan_arm.qpos[i]) = qpos[sim_arm.qpos[i]];
    (*plan_qvel)(plan_arm.dofs[i]) = qvel[sim_arm.dofs[i]];
  }
  if (plan_arm.floating && sim_arm.floating) {
    for (int k = 0; k < 7; ++k) (*plan_qpos)(plan_arm.free_qpos + k) = qpos[sim_arm.free_qpos + k];
    for (int k = 0; k < 6; ++k) (*plan_qvel)(plan_arm.free_dof + k) = qvel[sim_arm.free_dof + k];
  }
}

RunResult Run(const RunSetup& setup, Planner& planner, const std::vector<RunObserver*>& observers) {
  const mjModel* m = setup.model;
  const PlannerSetup& ps = setup.planner;
  const ArmIndex& arm = setup.arm ? *setup.arm : *ps.arm;
  const ArmIndex& plan_arm = *ps.arm;
  Compensator* compensator = setup.compensator;
  const double dt = m->opt.timestep;
  RunResult result;
  Clock::time_point run_start = Clock::now();
  if (plan_arm.n() != arm.n()) throw InputError("the planner's model has a different arm");
  if (plan_arm.compensated()) throw InputError("the planner's model must be the arm alone");

  // initial state
  InstallMujocoHandlers();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  const Eigen::VectorXd& qpos0 = setup.qpos0.size() ? setup.qpos0 : ps.qpos0;
  const Eigen::VectorXd& qvel0 = setup.qvel0.size() ? setup.qvel0 : ps.qvel0;
  if (qpos0.size() != m->nq || qvel0.size() != m->nv) throw InputError("initial state has the wrong size");
  mju_copy(d->qpos, qpos0.data(), m->nq);
  mju_copy(d->qvel, qvel0.data(), m->nv);
  MujocoGuarded("mj_forward (initial state)", [&] { mj_forward(m, d); });
  Eigen::Vector3d base_p0 = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * arm.base_body);
  Eigen::Matrix3d base_R0 =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * arm.base_body);

  // planner
  Clock::time_point t0 = Clock::now();
  planner.Reset(ps);  // InputError propagates: bad settings are bad input
  result.reset_wall_s = Seconds(Clock::now() - t0);

  if (compensator) {
    CompensatorSetup cs;
    cs.model = m;
    cs.arm = &arm;
    cs.w_force = ps.w_force;
    cs.w_moment = ps.w_moment;
    cs.dt = dt;
    compensator->Reset(cs);
  }

  RunInfo info;
  info.setup = &setup;
  info.arm = &arm;
  info.diagnostic_names = planner.DiagnosticNames();
  info.planner_info = planner.Info();
  if (compensator) {
    info.compensator_diagnostic_names = compensator->DiagnosticNames();
    info.compensator_info = compensator->Info();
  }
  for (RunObserver* o : observers) o->OnStart(info);

  // ends of the paper's planner steps, as tick indices
  std::map<long, int> step_ends;
  for (int i = 1; i <= ps.plan_steps; ++i) step_ends[ps.StepEndTick(i)] = i;
  auto step_end_at = [&](long k) {
    auto it = step_ends.find(k);
    return it == step_ends.end() ? 0 : it->second;
  };

  TrackingController controller(m, arm, setup.tracking, compensator);
  JointPlan plan;
  ActiveControl active;
  active.data = d;
  active.controller = &controller;
  active.plan = &plan;
  ControlScope scope(&active);

  const std::vector<int> rows = TaskRows(ps.task);
  const bool has_orientation = HasOrientation(ps.task);
  // sensors whose evaluation runs mj_rnePostConstraint (MuJoCo 2.2.2's mj_sensorAcc), so that
  // body accelerations (cacc) are current after mj_forward
  bool has_acc_sensor = false;
  if (!(m->opt.disableflags & mjDSBL_SENSOR)) {
    for (int i = 0; i < m->nsensor; ++i) {
      const int type = m->sensor_type[i];
      has_acc_sensor |= type == mjSENS_ACCELEROMETER || type == mjSENS_FORCE || type == mjSENS_TORQUE ||
                        type == mjSENS_FRAMELINACC || type == mjSENS_FRAMEANGACC ||
                        (type == mjSENS_USER && m->sensor_needstage[i] == mjSTAGE_ACC);
    }
  }
  const long ticks = std::lround(setup.duration / dt);
  Sample sample;
  sample.floating = arm.floating;
  sample.compensated = compensator != nullptr;
  sample.data = d;
  PlannerState state;
  Eigen::VectorXd qd_ref, qdd_ref;
  std::vector<char> snapshot;
  std::string stop_reason;

  Clock::time_point loop_start = Clock::now();
  try {
    for (long k = 0; k <= ticks; ++k) {
      d->time = k * dt;  // no drift of the clock over long runs
      if (int signal = StopSignal()) {
        result.interrupted = signal;
        throw RunError(fmt::format("interrupted by {} at t = {:.4f} s", SignalName(signal), d->time));
      }

      // 1. re-plan when the plan runs out
      if (plan.size() == 0 || d->time >= plan.end_time() - 0.5 * dt) {
        state.time = d->time;
        ToPlannerCoordinates(m, arm, d->qpos, d->qvel, ps.model, plan_arm, &state.qpos, &state.qvel);
        if (setup.check_planner_isolation) {
          snapshot.assign(static_cast<const char*>(d->buffer),
                          static_cast<const char*>(d->buffer) + d->nbuffer);
        }
        Clock::time_point p0 = Clock::now();
        planner.Plan(state, &plan);
        result.plan_wall_s += Seconds(Clock::now() - p0);
        if (setup.check_planner_isolation &&
            std::memcmp(snapshot.data(), d->buffer, d->nbuffer) != 0) {
          throw RunError("the planner changed the simulated mjData at t = " + std::to_string(d->time));
        }
        ++result.plan_calls;
        if (plan.size() == 0 || plan.end_time() <= d->time + 0.5 * dt) {
          throw RunError("planner returned an empty plan at t = " + std::to_string(d->time));
        }
      }

      // 2-3. forward dynamics at t with the controller's torques: the first half of mj_step
      //      (state checks, forward, acceleration check), done once per tick
      //      (a MuJoCo error inside becomes a RunError here; the control callback catches its own)
      MujocoGuarded("mj_forward", [&] {
        mj_checkPos(m, d);
        mj_checkVel(m, d);
        mj_forward(m, d);
        mj_checkAcc(m, d);
      });
      CheckState(m, d, active, "forward");

      // 4. measure
      sample.t = d->time;
      sample.q.resize(arm.n());
      sample.qd.resize(arm.n());
      sample.qdd.resize(arm.n());
      for (int i = 0; i < arm.n(); ++i) {
        sample.q(i) = d->qpos[arm.qpos[i]];
        sample.qd(i) = d->qvel[arm.dofs[i]];
        sample.qdd(i) = d->qacc[arm.dofs[i]];
      }
      plan.Evaluate(d->time, &sample.q_ref, &qd_ref, &qdd_ref);
      sample.reaction = MeasuredBaseReaction(m, d, arm);
      sample.cost = ReactionCost(sample.reaction, ps.w_force, ps.w_moment);
      if (arm.floating) sample.base = MeasureBaseMotion(d, arm, base_p0, base_R0);
      PoseSample ref = ps.path->Evaluate(d->time);
      Eigen::Vector3d p;
      Eigen::Matrix3d R;
      EndEffectorPose(d, arm, &p, &R);
      Vector6d e = PoseError(ref, p, R);
      sample.ee = p;
      sample.ee_ref = ref.p;
      sample.ee_ref_acc = ref.a;
      // the tip's linear acceleration from MuJoCo's body accelerations (cacc, computed by the
      // acceleration-stage sensors' mj_rnePostConstraint, or here for a model without them)
      mjtNum acc[6];
      MujocoGuarded("tip acceleration", [&] {
        if (!has_acc_sensor) mj_rnePostConstraint(m, d);
        mj_objectAcceleration(m, d, mjOBJ_SITE, arm.ee_site, acc, 0);
      });
      sample.ee_acc = Eigen::Vector3d(acc[3], acc[4], acc[5]);
      sample.path_err = e.head<3>().norm();
      sample.ori_err = 0;
      if (has_orientation) {
        double sq = 0;
        for (int r : rows) {
          if (r >= 3) sq += e(r) * e(r);
        }
        sample.ori_err = std::sqrt(sq);
      }
      planner.Diagnostics(d->time, &sample.diagnostics);
      sample.step_end = step_end_at(k);
      if (compensator) {
        // saturation since the last tick (the previous step's stages and this forward)
        std::string saturation = controller.TakeSaturation();
        sample.saturated = !saturation.empty();
        if (sample.saturated) {
          if (result.saturated_ticks++ == 0) {
            result.first_saturation_t = d->time;
            result.first_saturation = saturation;
          }
        }
        if (sample.saturated && setup.stop_on_saturation) {
          stop_reason = "device saturated at t = " + std::to_string(d->time) + " s: " + saturation;
        }
        sample.arm_reaction = MeasuredArmReaction(d, arm);
        const int na = arm.n_aux(), nt = static_cast<int>(arm.thrusters.size());
        sample.aux_q.resize(na);
        sample.aux_qd.resize(na);
        sample.aux_qdd.resize(na);
        sample.aux_ctrl.resize(na);
        for (int i = 0; i < na; ++i) {
          sample.aux_q(i) = d->qpos[arm.aux_qpos[i]];
          sample.aux_qd(i) = d->qvel[arm.aux_dofs[i]];
          sample.aux_qdd(i) = d->qacc[arm.aux_dofs[i]];
          sample.aux_ctrl(i) = d->ctrl[arm.aux_actuators[i]];
        }
        sample.thrust.resize(nt);
        for (int i = 0; i < nt; ++i) sample.thrust(i) = d->ctrl[arm.thrusters[i]];
        compensator->Diagnostics(&sample.compensator_diagnostics);
        compensator->Observe(d->time, sample.reaction, sample.saturated);
      }
      for (RunObserver* o : observers) o->OnSample(sample);
      if (!stop_reason.empty()) throw RunError(stop_reason);  // after logging the instant
      if (k == ticks) break;

      // 5. integrate to t + dt from that forward pass: mj_step's second half (the implicit
      //    integrator has no public entry point in MuJoCo 2.2.2: mj_step repeats the pass)
      MujocoGuarded("integration", [&] {
        if (m->opt.integrator == mjINT_RK4) {
          mj_RungeKutta(m, d, 4);
        } else if (m->opt.integrator == mjINT_EULER) {
          mj_Euler(m, d);
        } else {
          mj_step(m, d);
        }
      });
      ++result.sim_steps;
      CheckState(m, d, active, "step");
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // RunError, or anything a planner let escape
    result.ok = false;
    result.reason = e.what();
  }
  result.loop_wall_s = Seconds(Clock::now() - loop_start) - result.plan_wall_s;
  result.wall_s = Seconds(Clock::now() - run_start);
  for (RunObserver* o : observers) o->OnFinish(result);
  return result;
}

}  // namespace basereact
