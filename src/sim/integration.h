/// \file
/// MuJoCo 2.2.2's RK4 step, with a hook after each stage's forward pass.
///
/// RungeKutta4 takes the step mj_RungeKutta(m, d, 4) takes, operation for operation (bit for bit:
/// tests/realism/friction_test.cc), from the forward pass already in d: three stage passes
/// mj_forwardSkip(m, d, mjSTAGE_NONE, 1) and the final update with the tableau's weights. After
/// each stage pass it calls `correct`, which may change d->qacc and d->act_dot before they enter
/// the step (StageFriction adds the joints' friction there). If `correct` declines, the state the
/// step started from is restored and RungeKutta4 returns false, so that the caller can take the
/// step another way.
#ifndef BASEREACT_SIM_INTEGRATION_H_
#define BASEREACT_SIM_INTEGRATION_H_

#include <mujoco/mujoco.h>

#include <array>
#include <functional>
#include <vector>

namespace basereact {

/// The state and derivatives of the four stages of an RK4 step (reused step to step).
struct RungeKuttaScratch {
  std::array<std::vector<mjtNum>, 4> x;  // qpos, qvel, act of each stage (nq + nv + na)
  std::array<std::vector<mjtNum>, 4> f;  // qacc, act_dot of each stage (nv + na)
  std::vector<mjtNum> dx;                // the weighted sum of velocities and derivatives
  std::vector<mjtNum> warmstart;         // qacc_warmstart at the start, restored on decline
};

/// One RK4 step of m from d's forward pass, `correct` applied after each stage's pass.
/// \param[in] m        the model the stages run on
/// \param[in,out] d    its data after mj_forward (the first stage); after the step, the new
///                     state, as mj_RungeKutta leaves it (qacc, act_dot: the last stage's)
/// \param[in] correct  called with (m, d) after each stage's mj_forwardSkip; false declines
/// \param[in,out] s    scratch
/// \return false if `correct` declined: d's state (time, qpos, qvel, act, qacc, act_dot,
///         qacc_warmstart) is then the one the step started from
bool RungeKutta4(const mjModel* m, mjData* d,
                 const std::function<bool(const mjModel*, mjData*)>& correct, RungeKuttaScratch* s);

}  // namespace basereact

#endif  // BASEREACT_SIM_INTEGRATION_H_
