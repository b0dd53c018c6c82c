// The shared rollout's cheaper stages (docs/planning-cost.md) give the numbers of the stages they
// replace, bit for bit (tolerance zero, compared as bytes: a -0.0 for a +0.0 would fail): the base
// coupling from MuJoCo's sparse M, ScratchPosVel (no geoms, no mj_passive where its forces vanish),
// the drift's body accelerations without the forces, and the rollout's point; and `rns`'s
// floating-base w0 from the drift (linear in qacc) against the second force recursion, to rounding.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/dynamics.h"
#include "model/kinematics.h"
#include "model/reaction_model.h"
#include "model/rollout.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

// Same size and the same bytes (tolerance zero, signed zeros and NaN payloads included).
template <typename A, typename B>
bool SameBits(const A& a, const B& b) {
  // (an empty matrix's data() may be null, which memcmp must not be given)
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}
bool SameBits(const double* a, const double* b, int n) {
  return n == 0 || std::memcmp(a, b, sizeof(double) * n) == 0;
}

// The base coupling as ComputeBaseCoupling computed it before the sparse-M stage: a dense M from
// mj_fullM, then -M_bb^-1 [M_ba, c_b].
BaseCoupling CouplingFromDenseM(const mjModel* m, const mjData* d, const ArmIndex& arm) {
  RowMatrix M(m->nv, m->nv);
  mj_fullM(m, M.data(), d->qM);
  Eigen::Matrix<double, 6, 6> Mbb = M.block<6, 6>(arm.free_dof, arm.free_dof);
  Eigen::Matrix<double, 6, Eigen::Dynamic> Mba(6, arm.n());
  Eigen::Matrix<double, 6, 1> cb;
  for (int k = 0; k < 6; ++k) {
    cb(k) = d->qfrc_bias[arm.free_dof + k] - d->qfrc_passive[arm.free_dof + k];
    for (int i = 0; i < arm.n(); ++i) Mba(k, i) = M(arm.free_dof + k, arm.dofs[i]);
  }
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(Mbb);
  BaseCoupling out;
  out.G = -llt.solve(Mba);
  out.g = -llt.solve(cb);
  return out;
}

class RolloutExactTest : public MujocoTest {
 protected:
  // A prepared run of `example` on `base` (rns: any planner would do).
  const PlannerSetup& Setup(const std::string& example, const std::string& base) {
    run_ = PrepareRun(LoadScenario(example, {"planner=rns", "base=" + base}));
    return run_->setup.planner;
  }
  // A moving state near the start: arm angles +-1 rad, every velocity +-1, and on a floating
  // base a moved and turned base (an unnormalized quaternion: mj_kinematics normalizes it).
  void RandomState(const PlannerSetup& setup, Eigen::VectorXd* qpos, Eigen::VectorXd* qvel) {
    std::uniform_real_distribution<double> u(-1, 1);
    const ArmIndex& arm = *setup.arm;
    *qpos = setup.qpos0;
    for (int i = 0; i < arm.n(); ++i) (*qpos)(arm.qpos[i]) += u(rng_);
    if (arm.floating) {
      const int a = setup.model->jnt_qposadr[setup.model->dof_jntid[arm.free_dof]];
      for (int k = 0; k < 3; ++k) (*qpos)(a + k) += u(rng_);
      for (int k = 3; k < 7; ++k) (*qpos)(a + k) = u(rng_) + (k == 3 ? 2 : 0);
    }
    qvel->resize(setup.model->nv);
    for (int v = 0; v < setup.model->nv; ++v) (*qvel)(v) = u(rng_);
  }
  std::unique_ptr<PreparedRun> run_;
  std::mt19937 rng_{26};
};

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using Data = std::unique_ptr<mjData, DataDeleter>;

void SetState(const mjModel* m, mjData* d, const Eigen::VectorXd& qpos,
              const Eigen::VectorXd& qvel) {
  mju_copy(d->qpos, qpos.data(), m->nq);
  mju_copy(d->qvel, qvel.data(), m->nv);
}

TEST_F(RolloutExactTest, BaseCouplingFromTheSparseInertiaIsTheDenseOnesBitForBit) {
  for (const std::string example : {"example3", "example6"}) {
    const PlannerSetup& setup = Setup(example, "floating");
    const mjModel* m = setup.model;
    Data d(mj_makeData(m));
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd qpos, qvel;
      RandomState(setup, &qpos, &qvel);
      SetState(m, d.get(), qpos, qvel);
      ComputePosVel(m, d.get());
      const BaseCoupling old = CouplingFromDenseM(m, d.get(), *setup.arm);
      const BaseCoupling now = ComputeBaseCoupling(m, d.get(), *setup.arm);
      ASSERT_GT(old.G.norm(), 0) << example;
      ASSERT_GT(old.g.norm(), 0) << example;  // moving: Coriolis terms
      EXPECT_TRUE(SameBits(now.G, old.G)) << example << " trial " << trial;
      EXPECT_TRUE(SameBits(now.g, old.g)) << example << " trial " << trial;
    }
  }
}

TEST_F(RolloutExactTest, SolveInPlaceIsSolveBitForBit) {
  // llt.solveInPlace on the 6 x n type llt.solve(M_ba) evaluates into, and SolveCouplingLlt
  // (ComputeBaseCoupling's), against llt.solve; random SPD matrices and right-hand sides of
  // scales 1e-3..1e3
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = 1 + trial % 12;
    Eigen::Matrix<double, 6, 6> X;
    for (int k = 0; k < 36; ++k) X.data()[k] = normal(rng_);
    const Eigen::Matrix<double, 6, 6> S =
        X * X.transpose() + 0.1 * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, 6, Eigen::Dynamic> R(6, n);
    for (int k = 0; k < R.size(); ++k) R.data()[k] = normal(rng_) * std::pow(10.0, trial % 7 - 3);
    Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(S);
    Eigen::MatrixXd old = -llt.solve(R);
    Eigen::Matrix<double, 6, Eigen::Dynamic> in_place = R;
    llt.solveInPlace(in_place);
    Eigen::MatrixXd now = -in_place;
    ASSERT_TRUE(SameBits(now, old)) << "trial " << trial;
    Eigen::Matrix<double, 6, Eigen::Dynamic> written_out = R;
    SolveCouplingLlt(llt, &written_out);
    now = -written_out;
    ASSERT_TRUE(SameBits(now, old)) << "trial " << trial;
  }
}

TEST_F(RolloutExactTest, ScratchPosVelIsComputePosVelBitForBit) {
  for (const std::string example : {"example3", "example6"}) {
    for (const std::string base : {"mounted", "floating"}) {
      const PlannerSetup& setup = Setup(example, base);
      const mjModel* m = setup.model;
      ASSERT_TRUE(PassiveForcesVanish(m)) << example << " " << base;
      // and with damping on every dof (mj_passive then runs: forces that do not vanish)
      mjModel* damped = mj_copyModel(nullptr, m);
      for (int v = 0; v < damped->nv; ++v) damped->dof_damping[v] = 0.5 + v;
      EXPECT_FALSE(PassiveForcesVanish(damped));
      for (const mjModel* model : {m, static_cast<const mjModel*>(damped)}) {
        ScratchPosVel stages(model);
        Data a(mj_makeData(model)), b(mj_makeData(model));
        for (int trial = 0; trial < 20; ++trial) {
          Eigen::VectorXd qpos, qvel;
          RandomState(setup, &qpos, &qvel);
          const bool inertia = trial % 4 != 3;
          SetState(model, a.get(), qpos, qvel);
          SetState(model, b.get(), qpos, qvel);
          ComputePosVel(model, a.get(), inertia);
          stages.Compute(b.get(), inertia);
          const std::string at = example + " " + base + " trial " + std::to_string(trial);
          const mjData *x = a.get(), *y = b.get();
          EXPECT_TRUE(SameBits(x->qpos, y->qpos, model->nq)) << at;
          EXPECT_TRUE(SameBits(x->xpos, y->xpos, 3 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->xquat, y->xquat, 4 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->xmat, y->xmat, 9 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->xipos, y->xipos, 3 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->ximat, y->ximat, 9 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->xanchor, y->xanchor, 3 * model->njnt)) << at;
          EXPECT_TRUE(SameBits(x->xaxis, y->xaxis, 3 * model->njnt)) << at;
          EXPECT_TRUE(SameBits(x->site_xpos, y->site_xpos, 3 * model->nsite)) << at;
          EXPECT_TRUE(SameBits(x->site_xmat, y->site_xmat, 9 * model->nsite)) << at;
          EXPECT_TRUE(SameBits(x->subtree_com, y->subtree_com, 3 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->cinert, y->cinert, 10 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->cdof, y->cdof, 6 * model->nv)) << at;
          EXPECT_TRUE(SameBits(x->cvel, y->cvel, 6 * model->nbody)) << at;
          EXPECT_TRUE(SameBits(x->cdof_dot, y->cdof_dot, 6 * model->nv)) << at;
          if (!inertia) continue;
          EXPECT_TRUE(SameBits(x->qM, y->qM, model->nM)) << at;
          EXPECT_TRUE(SameBits(x->qfrc_passive, y->qfrc_passive, model->nv)) << at;
          EXPECT_TRUE(SameBits(x->qfrc_bias, y->qfrc_bias, model->nv)) << at;
          if (model == damped) {
            EXPECT_GT(Eigen::Map<const Eigen::VectorXd>(y->qfrc_passive, model->nv).norm(), 0);
          }
        }
      }
      mj_deleteModel(damped);
    }
  }
}

TEST_F(RolloutExactTest, DriftWithoutTheForcesIsTheRecursionsBitForBit) {
  for (const std::string example : {"example3", "example6"}) {
    for (const std::string base : {"mounted", "floating"}) {
      const PlannerSetup& setup = Setup(example, base);
      const mjModel* m = setup.model;
      const ArmIndex& arm = *setup.arm;
      const int site_body = m->site_bodyid[arm.ee_site];
      Data a(mj_makeData(m)), b(mj_makeData(m));
      for (int trial = 0; trial < 30; ++trial) {
        Eigen::VectorXd qpos, qvel;
        RandomState(setup, &qpos, &qvel);
        SetState(m, a.get(), qpos, qvel);
        SetState(m, b.get(), qpos, qvel);
        ComputePosVel(m, a.get(), arm.floating);
        ComputePosVel(m, b.get(), arm.floating);
        EndEffector full, fast;
        ComputeEndEffector(m, a.get(), arm, &full, /*drift_forces=*/true);
        ComputeEndEffector(m, b.get(), arm, &fast, /*drift_forces=*/false);
        const std::string at = example + " " + base + " trial " + std::to_string(trial);
        ASSERT_GT(full.drift.norm(), 0) << at;
        EXPECT_TRUE(SameBits(fast.drift, full.drift)) << at;
        EXPECT_TRUE(SameBits(fast.J, full.J)) << at;
        EXPECT_TRUE(SameBits(fast.vel, full.vel)) << at;
        EXPECT_TRUE(SameBits(a->cacc, b->cacc, 6 * (site_body + 1))) << at;
      }
    }
  }
}

TEST_F(RolloutExactTest, RolloutPointIsTheOldStagesBitForBit) {
  // the rollout's Evaluate against ComputePosVel, the dense-M coupling and the drift with forces
  for (const std::string example : {"example3", "example6"}) {
    for (const std::string base : {"mounted", "floating"}) {
      const PlannerSetup& setup = Setup(example, base);
      const mjModel* m = setup.model;
      const ArmIndex& arm = *setup.arm;
      const std::vector<int> rows = TaskRows(setup.task);
      KinematicRollout rollout(setup);
      Data d(mj_makeData(m));
      for (int trial = 0; trial < 20; ++trial) {
        Eigen::VectorXd qpos, qvel;
        RandomState(setup, &qpos, &qvel);
        const RolloutPoint& p = rollout.Evaluate(0.1 * trial, qpos, qvel);
        SetState(m, d.get(), qpos, qvel);
        ComputePosVel(m, d.get(), arm.floating);
        BaseCoupling coupling;
        if (arm.floating) {
          coupling = CouplingFromDenseM(m, d.get(), arm);
        } else {
          coupling.G.resize(0, arm.n());
        }
        EndEffector ee;
        ComputeEndEffector(m, d.get(), arm, &ee, /*drift_forces=*/true);
        const TaskModel task = ComputeTaskModel(arm, ee, coupling, rows);
        const std::string at = example + " " + base + " trial " + std::to_string(trial);
        EXPECT_TRUE(SameBits(p.coupling.G, coupling.G)) << at;
        EXPECT_TRUE(SameBits(p.coupling.g, coupling.g)) << at;
        EXPECT_TRUE(SameBits(p.ee.drift, ee.drift)) << at;
        EXPECT_TRUE(SameBits(p.ee.J, ee.J)) << at;
        EXPECT_TRUE(SameBits(p.task.A, task.A)) << at;
        EXPECT_TRUE(SameBits(p.task.h, task.h)) << at;
        ASSERT_GT(task.h.norm(), 0) << at;
      }
    }
  }
}

TEST_F(RolloutExactTest, FloatingW0FromTheDriftIsTheRecursionsToRounding) {
  double worst = 0;  // the largest |w0_linear - w0_recursion| / |w0_recursion| seen
  for (const std::string example : {"example3", "example6"}) {
    const PlannerSetup& setup = Setup(example, "floating");
    const ArmIndex& arm = *setup.arm;
    KinematicRollout rollout(setup);
    rollout.set_drift_forces(true);
    for (int trial = 0; trial < 30; ++trial) {
      Eigen::VectorXd qpos, qvel;
      RandomState(setup, &qpos, &qvel);
      const RolloutPoint p = rollout.Evaluate(0.5, qpos, qvel);
      ReactionModel linear =
          ComputeReactionModel(setup.model, rollout.scratch(), arm, p.coupling, true, true);
      rollout.Evaluate(0.5, qpos, qvel);
      ReactionModel recursion =
          ComputeReactionModel(setup.model, rollout.scratch(), arm, p.coupling, true, false);
      const std::string at = example + " trial " + std::to_string(trial);
      EXPECT_TRUE(SameBits(linear.B, recursion.B)) << at;
      ASSERT_GT(recursion.w0.norm(), 0) << at;
      // w is linear in qacc: the two differ by rounding only, of sums of ~nbody terms of the
      // size of |w0| (1e-12 relative is ~5000 ulp; a wrong base column would be off by O(1))
      EXPECT_LE((linear.w0 - recursion.w0).norm(), 1e-12 * recursion.w0.norm())
          << at << "\n"
          << linear.w0.transpose() << "\n"
          << recursion.w0.transpose();
      worst = std::max(worst, (linear.w0 - recursion.w0).norm() / recursion.w0.norm());
    }
  }
  RecordProperty("worst_relative_difference", fmt::format("{:.3g}", worst));
}

// The twin of ArmMomentumColumns: the sum over the arm's bodies of their COM Jacobians,
// -[m J_c; m (c - O) x J_c + I J_w] (6 x nv), as ComputeReactionModel computed B before.
RowMatrix MomentumColumnsFromBodyJacobians(const mjModel* m, const mjData* d, const ArmIndex& arm) {
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  const Eigen::Vector3d O = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.mount_site);
  RowMatrix full = RowMatrix::Zero(6, m->nv), jacp(3, m->nv), jacr(3, m->nv);
  for (int b = arm.link1_body; b < m->nbody; ++b) {
    if (!InSubtree(m, b, arm.link1_body)) continue;
    mj_jacBodyCom(m, d, jacp.data(), jacr.data(), b);
    const Eigen::Vector3d r = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b) - O;
    const RowMat3 R = Eigen::Map<const RowMat3>(d->ximat + 9 * b);
    const Eigen::Matrix3d I =
        R * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
    Eigen::Matrix3d skew;
    skew << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    full.topRows<3>() -= m->body_mass[b] * jacp;
    full.bottomRows<3>() -= m->body_mass[b] * skew * jacp + I * jacr;
  }
  return full;
}

TEST_F(RolloutExactTest, MomentumColumnsAreTheSumOfBodyJacobiansToRounding) {
  double worst = 0;  // the largest column difference relative to the column's norm
  for (const std::string example : {"example1", "example3", "example6"}) {
    for (const std::string base : {"mounted", "floating"}) {
      const PlannerSetup& setup = Setup(example, base);
      const mjModel* m = setup.model;
      const ArmIndex& arm = *setup.arm;
      Data d(mj_makeData(m));
      for (int trial = 0; trial < 30; ++trial) {
        Eigen::VectorXd qpos, qvel;
        RandomState(setup, &qpos, &qvel);
        SetState(m, d.get(), qpos, qvel);
        ComputePosVel(m, d.get());
        const RowMatrix full = MomentumColumnsFromBodyJacobians(m, d.get(), arm);
        Eigen::Matrix<double, 6, Eigen::Dynamic> arm_cols;
        Eigen::Matrix<double, 6, 6> base_cols;
        ArmMomentumColumns(m, d.get(), arm, &arm_cols, arm.floating ? &base_cols : nullptr);
        const std::string at = example + " " + base + " trial " + std::to_string(trial);
        ASSERT_EQ(arm_cols.cols(), arm.n()) << at;
        std::vector<std::pair<Eigen::Matrix<double, 6, 1>, Eigen::Matrix<double, 6, 1>>> pairs;
        for (int i = 0; i < arm.n(); ++i)
          pairs.emplace_back(arm_cols.col(i), full.col(arm.dofs[i]));
        if (arm.floating) {
          for (int k = 0; k < 6; ++k)
            pairs.emplace_back(base_cols.col(k), full.col(arm.free_dof + k));
        }
        // rounding relative to the matrix's largest column (a column's own norm can be far below
        // the terms summed into it: example 6's last roll joint, 1e-3 against ~1)
        double scale = 0;
        for (const auto& pair : pairs) scale = std::max(scale, pair.second.norm());
        ASSERT_GT(scale, 1e-3) << at;
        for (size_t c = 0; c < pairs.size(); ++c) {
          // sums of ~nbody products in another order: ~100 ulp of the largest column
          EXPECT_LE((pairs[c].first - pairs[c].second).norm(), 1e-13 * scale)
              << at << " column " << c << "\n"
              << pairs[c].first.transpose() << "\n"
              << pairs[c].second.transpose();
          worst = std::max(worst, (pairs[c].first - pairs[c].second).norm() / scale);
        }
      }
    }
  }
  RecordProperty("worst_relative_difference", fmt::format("{:.3g}", worst));
}

}  // namespace
}  // namespace basereact
