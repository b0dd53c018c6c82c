#include "sim/integration.h"

namespace basereact {

namespace {

// The classic RK4 tableau, as MuJoCo writes it: stage i's state adds kA[i-1][j] of stage j's
// derivatives, at time t + kC[i-1] h; the step adds kB[j] of each.
constexpr mjtNum kA[3][3] = {{0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 1}};
constexpr mjtNum kB[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};

void SetState(const mjModel* m, mjData* d, const std::vector<mjtNum>& x) {
  mju_copy(d->qpos, x.data(), m->nq);
  mju_copy(d->qvel, x.data() + m->nq, m->nv);
  mju_copy(d->act, x.data() + m->nq + m->nv, m->na);
}

void GetDerivatives(const mjModel* m, const mjData* d, std::vector<mjtNum>* f) {
  mju_copy(f->data(), d->qacc, m->nv);
  mju_copy(f->data() + m->nv, d->act_dot, m->na);
}

}  // namespace

bool RungeKutta4(const mjModel* m, mjData* d,
                 const std::function<bool(const mjModel*, mjData*)>& correct,
                 RungeKuttaScratch* s) {
  const int nq = m->nq, nv = m->nv, na = m->na;
  const mjtNum h = m->opt.timestep, t0 = d->time;
  for (int i = 0; i < 4; ++i) {
    s->x[i].resize(nq + nv + na);
    s->f[i].resize(nv + na);
  }
  s->dx.resize(2 * nv + na);
  mjtNum* dx = s->dx.data();

  // stage 1: the forward pass already made
  mju_copy(s->x[0].data(), d->qpos, nq);
  mju_copy(s->x[0].data() + nq, d->qvel, nv);
  mju_copy(s->x[0].data() + nq + nv, d->act, na);
  GetDerivatives(m, d, &s->f[0]);
  s->warmstart.assign(d->qacc_warmstart, d->qacc_warmstart + nv);

  // stages 2-4
  for (int i = 1; i < 4; ++i) {
    mjtNum c = 0;
    for (int j = 0; j < i; ++j) c += kA[i - 1][j];
    mju_zero(dx, 2 * nv + na);
    for (int j = 0; j < i; ++j) {
      mju_addToScl(dx, s->x[j].data() + nq, kA[i - 1][j], nv);
      mju_addToScl(dx + nv, s->f[j].data(), kA[i - 1][j], nv + na);
    }
    mju_copy(s->x[i].data(), s->x[0].data(), nq + nv + na);
    mj_integratePos(m, s->x[i].data(), dx, h);
    mju_addToScl(s->x[i].data() + nq, dx + nv, h, nv + na);
    SetState(m, d, s->x[i]);
    d->time = t0 + c * h;
    mj_forwardSkip(m, d, mjSTAGE_NONE, 1);
    if (!correct(m, d)) {
      d->time = t0;
      SetState(m, d, s->x[0]);
      mju_copy(d->qacc, s->f[0].data(), nv);
      mju_copy(d->act_dot, s->f[0].data() + nv, na);
      mju_copy(d->qacc_warmstart, s->warmstart.data(), nv);
      return false;
    }
    GetDerivatives(m, d, &s->f[i]);
  }

  // the step: the weighted derivatives, from the state at the start (qacc and act_dot stay the
  // last stage's, as mj_RungeKutta leaves them)
  mju_zero(dx, 2 * nv + na);
  for (int j = 0; j < 4; ++j) {
    mju_addToScl(dx, s->x[j].data() + nq, kB[j], nv);
    mju_addToScl(dx + nv, s->f[j].data(), kB[j], nv + na);
  }
  SetState(m, d, s->x[0]);
  mju_addToScl(d->act, dx + 2 * nv, h, na);
  mju_addToScl(d->qvel, dx + nv, h, nv);
  mj_integratePos(m, d->qpos, dx, h);
  d->time = t0 + h;
  return true;
}

}  // namespace basereact
