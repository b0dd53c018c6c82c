#include "realism/friction.h"

#include <algorithm>
#include <cmath>

namespace basereact {

namespace {

constexpr int kMaxActiveSetIterations = 50;

}  // namespace

bool StageFriction::Applies(const mjModel* m) {
  if (m->opt.integrator != mjINT_RK4) return false;
  if (m->opt.disableflags & (mjDSBL_FRICTIONLOSS | mjDSBL_CONSTRAINT)) return false;
  for (int t = 0; t < m->ntendon; ++t) {
    if (m->tendon_frictionloss[t] > 0) return false;
  }
  for (int v = 0; v < m->nv; ++v) {
    if (m->dof_frictionloss[v] > 0) return true;
  }
  return false;
}

bool StageFriction::Read(const mjModel* m, const mjData* d) {
  const int nefc = d->nefc;
  dof_.resize(nefc);
  limit_.resize(nefc);
  R_.resize(nefc);
  B_.resize(nefc);
  force_.resize(nefc);
  for (int i = 0; i < nefc; ++i) {
    if (d->efc_type[i] != mjCNSTR_FRICTION_DOF) return false;
    dof_[i] = d->efc_id[i];
    limit_[i] = d->efc_frictionloss[i];
    R_[i] = d->efc_R[i];
    B_[i] = d->efc_KBIP[4 * i + 1];
    force_[i] = d->efc_force[i];
  }
  const int nv = m->nv;
  unit_.assign(static_cast<size_t>(nefc) * nv, 0);
  for (int i = 0; i < nefc; ++i) unit_[static_cast<size_t>(i) * nv + dof_[i]] = 1;
  minv_.resize(unit_.size());
  state_.resize(nefc);
  free_.resize(nefc);
  H_.resize(static_cast<size_t>(nefc) * nefc);
  L_.resize(H_.size());
  g_.resize(nefc);
  rhs_.resize(nefc);
  return true;
}

bool StageFriction::Init(const mjModel* m, mjData* scratch) {
  mj_resetData(m, scratch);
  mj_forward(m, scratch);
  const bool read = Read(m, scratch);
  std::fill(force_.begin(), force_.end(), 0);
  return read;
}

bool StageFriction::Forward(const mjModel* stage, mjData* d) {
  mj_forwardSkip(stage, d, mjSTAGE_NONE, /*skipsensor=*/1);
  if (!Correct(stage, d)) return false;
  mj_sensorPos(stage, d);
  mj_sensorVel(stage, d);
  mj_sensorAcc(stage, d);
  return true;
}

bool StageFriction::Correct(const mjModel* stage, mjData* d) {
  if (d->nefc > 0) return false;
  const int n = static_cast<int>(dof_.size()), nv = stage->nv;
  if (n == 0) return true;
  // the problem's data: M^-1 J^T, A + R, J a0 - aref
  mj_solveM(stage, d, minv_.data(), unit_.data(), n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) H_[i * n + j] = minv_[static_cast<size_t>(i) * nv + dof_[j]];
    H_[i * n + i] += R_[i];
    g_[i] = d->qacc[dof_[i]] + B_[i] * d->qvel[dof_[i]];
  }
  if (!SolveBox()) return false;
  for (int i = 0; i < n; ++i) {
    mju_addToScl(d->qacc, minv_.data() + static_cast<size_t>(i) * nv, force_[i], nv);
    d->qfrc_constraint[dof_[i]] += force_[i];
  }
  mju_copy(d->qacc_warmstart, d->qacc, nv);  // as MuJoCo's solve leaves it
  return true;
}

// The box QP min 1/2 f^T H f + g^T f, |f_i| <= F_i, by a primal-dual active set: fix the rows at
// their bounds, solve the free ones exactly (Cholesky of H's free block), then free the bound rows
// whose gradient points inside and bind the free rows that left the box, until nothing changes.
// Warm-started from the previous solve's bounds, one pass usually settles it.
bool StageFriction::SolveBox() {
  const int n = static_cast<int>(force_.size());
  for (int i = 0; i < n; ++i) {
    state_[i] = force_[i] >= limit_[i] ? 1 : (force_[i] <= -limit_[i] ? -1 : 0);
  }
  for (int iteration = 0; iteration < kMaxActiveSetIterations; ++iteration) {
    int k = 0;
    for (int i = 0; i < n; ++i) {
      if (state_[i] != 0) {
        force_[i] = state_[i] * limit_[i];
      } else {
        free_[k++] = i;
      }
    }
    // H_ff f_f = -g_f - H_fb f_b
    for (int a = 0; a < k; ++a) {
      const int i = free_[a];
      mjtNum r = -g_[i];
      for (int j = 0; j < n; ++j) {
        if (state_[j] != 0) r -= H_[i * n + j] * force_[j];
      }
      rhs_[a] = r;
      for (int b = 0; b <= a; ++b) {
        mjtNum s = H_[i * n + free_[b]];
        for (int c = 0; c < b; ++c) s -= L_[a * k + c] * L_[b * k + c];
        if (a == b) {
          if (!(s > 0)) return false;
          L_[a * k + a] = std::sqrt(s);
        } else {
          L_[a * k + b] = s / L_[b * k + b];
        }
      }
    }
    for (int a = 0; a < k; ++a) {
      mjtNum s = rhs_[a];
      for (int c = 0; c < a; ++c) s -= L_[a * k + c] * rhs_[c];
      rhs_[a] = s / L_[a * k + a];
    }
    for (int a = k - 1; a >= 0; --a) {
      mjtNum s = rhs_[a];
      for (int c = a + 1; c < k; ++c) s -= L_[c * k + a] * rhs_[c];
      rhs_[a] = s / L_[a * k + a];
    }
    for (int a = 0; a < k; ++a) force_[free_[a]] = rhs_[a];
    // the new active set
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int s = state_[i];
      if (s == 0) {
        if (force_[i] > limit_[i]) s = 1;
        if (force_[i] < -limit_[i]) s = -1;
      } else {
        mjtNum gradient = g_[i];
        for (int j = 0; j < n; ++j) gradient += H_[i * n + j] * force_[j];
        if (s * gradient > 0) s = 0;  // the cost falls towards the inside
      }
      changed = changed || s != state_[i];
      state_[i] = s;
    }
    if (!changed) return true;
  }
  return false;
}

}  // namespace basereact
