// basereact.PlannerSetup, PlannerState, RolloutPoint and JointPlan: what a Python planner's
// reset(setup) and plan(state) see and return (python_planner.h). Arrays cross as NumPy copies.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "python/python_planner.h"

namespace basereact::python {
namespace {

const char* TaskName(TaskSpace task) {
  switch (task) {
    case TaskSpace::kPosition2d:
      return "position2d";
    case TaskSpace::kPose2d:
      return "pose2d";
    case TaskSpace::kPosition3d:
      return "position3d";
    default:
      return "pose3d";
  }
}

// A Python law qdd = law(point) as an AccelerationLaw (called with the GIL held).
AccelerationLaw LawOf(const py::function& law) {
  return [law](const RolloutPoint& p) -> Eigen::VectorXd { return law(p).cast<Eigen::VectorXd>(); };
}

void BindSetup(py::module_& m) {
  using S = SetupHandle;
  py::class_<S, std::shared_ptr<S>>(m, "PlannerSetup",
                                    "Everything fixed for a run (model/planner.h PlannerSetup)")
      .def_property_readonly(
          "n", [](const S& s) { return s.setup.arm->n(); }, "arm joints (the plans' columns)")
      .def_property_readonly(
          "nq", [](const S& s) { return s.setup.model->nq; },
          "positions (dim qpos; a floating base's free joint first)")
      .def_property_readonly(
          "nv", [](const S& s) { return s.setup.model->nv; }, "velocities (dim qvel)")
      .def_property_readonly(
          "sim_dt", [](const S& s) { return s.setup.sim_dt; },
          "control tick (s): plans are sampled on it")
      .def_property_readonly(
          "plan_steps", [](const S& s) { return s.setup.plan_steps; },
          "paper planner steps per maneuver")
      .def_property_readonly(
          "step_length", [](const S& s) { return s.setup.StepLength(); }, "one planner step (s)")
      .def_property_readonly(
          "duration", [](const S& s) { return s.setup.path->duration(); },
          "the maneuver's duration (s)")
      .def_property_readonly("time_scale", [](const S& s) { return s.setup.time_scale; })
      .def_property_readonly(
          "w_force", [](const S& s) { return s.setup.w_force; }, "1/N")
      .def_property_readonly(
          "w_moment", [](const S& s) { return s.setup.w_moment; }, "1/(N m)")
      .def_property_readonly(
          "kp", [](const S& s) { return s.setup.gains.kp; }, "1/s^2")
      .def_property_readonly(
          "kd", [](const S& s) { return s.setup.gains.kd; }, "1/s")
      .def_property_readonly("task", [](const S& s) { return TaskName(s.setup.task); })
      .def_property_readonly(
          "task_rows", [](const S& s) { return TaskRows(s.setup.task); },
          "indices into [x y z rx ry rz] of the task coordinates")
      .def_property_readonly(
          "locked", [](const S& s) { return s.setup.locked; },
          "per arm joint: held at its initial angle")
      .def_property_readonly(
          "free_joints", [](const S& s) { return FreeJoints(s.setup); },
          "0-based indices of the arm joints not locked")
      .def_property_readonly("qpos0", [](const S& s) { return s.setup.qpos0; })
      .def_property_readonly("qvel0", [](const S& s) { return s.setup.qvel0; })
      .def(
          "next_step_boundary", [](const S& s, double t) { return s.setup.NextStepBoundary(t); },
          py::arg("t"), "start of the first planner step after t (s)")
      .def(
          "evaluate",
          [](S& s, double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
            s.Check();
            return s.rollout->Evaluate(t, qpos, qvel);  // a copy (the rollout reuses its own)
          },
          py::arg("t"), py::arg("qpos"), py::arg("qvel"),
          "the task model and commanded acceleration at state (qpos, qvel) at time t")
      .def(
          "plan_to_next_step",
          [](S& s, const StateHandle& state, const py::function& law) {
            s.Check();
            PlanHandle out;
            PlanToNextStep(s.setup, s.rollout.get(), state.state, LawOf(law), &out.plan);
            return out;
          },
          py::arg("state"), py::arg("law"),
          "integrates qdd = law(point) from state to the next planner step boundary on the "
          "simulation tick: the plan (model/rollout.h PlanToNextStep)");
}

void BindState(py::module_& m) {
  py::class_<StateHandle, std::shared_ptr<StateHandle>>(m, "PlannerState",
                                                        "The measured state at a planning instant")
      .def_property_readonly(
          "time", [](const StateHandle& s) { return s.state.time; }, "s")
      .def_property_readonly("qpos", [](const StateHandle& s) { return s.state.qpos; })
      .def_property_readonly("qvel", [](const StateHandle& s) { return s.state.qvel; });
}

void BindPoint(py::module_& m) {
  using P = RolloutPoint;
  py::class_<P>(m, "RolloutPoint",
                "One tick of a kinematic rollout: xdd_task = A qdd + h (model/rollout.h)")
      .def_property_readonly(
          "t", [](const P& p) { return p.t; }, "s")
      .def_property_readonly(
          "qd", [](const P& p) { return p.qd_a; }, "arm joint velocities (n)")
      .def_property_readonly(
          "A", [](const P& p) { return p.task.A; }, "task matrix (rows x n)")
      .def_property_readonly(
          "h", [](const P& p) { return p.task.h; }, "task drift (rows)")
      .def_property_readonly(
          "xdd_cmd", [](const P& p) { return p.xdd_cmd; },
          "commanded task acceleration with feedback (rows)")
      .def_property_readonly(
          "error", [](const P& p) { return Eigen::VectorXd(p.error); },
          "pose error [p_d - p; log(R_d R^T)] (6)")
      .def_property_readonly(
          "position", [](const P& p) { return Eigen::Vector3d(p.ee.p); },
          "end-effector position (m)")
      .def_property_readonly(
          "jacobian", [](const P& p) { return p.ee.J; }, "6 x nv");
}

void BindPlan(py::module_& m) {
  py::class_<PlanHandle>(m, "JointPlan", "An arm-joint reference on the simulation tick")
      .def_property_readonly("start_time", [](const PlanHandle& p) { return p.plan.start_time(); })
      .def_property_readonly("end_time", [](const PlanHandle& p) { return p.plan.end_time(); })
      .def_property_readonly(
          "size", [](const PlanHandle& p) { return p.plan.size(); }, "knots")
      .def_property_readonly("joints", [](const PlanHandle& p) { return p.plan.joints(); })
      .def(
          "evaluate",
          [](const PlanHandle& p, double t) {
            Eigen::VectorXd q, qd, qdd;
            p.plan.Evaluate(t, &q, &qd, &qdd);
            return py::make_tuple(q, qd, qdd);
          },
          py::arg("t"), "(q, qd, qdd) at time t");
}

}  // namespace

void BindPlannerTypes(py::module_& m) {
  BindSetup(m);
  BindState(m);
  BindPoint(m);
  BindPlan(m);
}

}  // namespace basereact::python
