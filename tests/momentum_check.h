// A run observer that checks the measured base reaction against momentum balance
// (model/reaction.h ReactionFromMomentum), shared by the composed-arm tests.
#ifndef BASEREACT_TESTS_MOMENTUM_CHECK_H_
#define BASEREACT_TESTS_MOMENTUM_CHECK_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>

#include "assembly/prepare_run.h"
#include "model/model.h"
#include "model/reaction.h"
#include "sim/runner.h"

namespace basereact {

// Records the measured reaction against momentum balance. On the station the mount sensors sit
// on the base body, which rides on the moving station (the SSRMS's LEE A, 243.66 kg): they read
// the arm's reaction plus the base body's own inertial force, -m a (its centre of mass's
// acceleration a), and its moment about the mount. That term is added to the arm's momentum
// balance here (its rotational part, I alpha with alpha ~ 1e-7 rad/s^2, is left out: ~1e-7 of
// the peak); a massless base adds nothing, and on the mounted and floating bases the term is not
// taken.
class ReactionCheck : public RunObserver {
 public:
  explicit ReactionCheck(const PreparedRun* run)
      : run_(run), scratch_(MakeData(run->model.get())) {}
  void OnSample(const Sample& s) override {
    const mjModel* m = run_->model.get();
    mjData* d = scratch_.get();
    Wrench w = ReactionFromMomentum(m, d, run_->arm, s.data->qpos, s.data->qvel, s.data->qacc);
    if (run_->arm.station()) {
      const Wrench base = RidingBase(s);
      w.force += base.force;
      w.moment += base.moment;
    }
    peak = std::max(peak, s.reaction.force.norm() + s.reaction.moment.norm());
    mismatch = std::max(
        {mismatch, (w.force - s.reaction.force).norm(), (w.moment - s.reaction.moment).norm()});
  }
  const PreparedRun* run_;
  DataPtr scratch_;
  double peak = 0, mismatch = 0;

 private:
  // The wrench LEE A's acceleration puts on the station (N, N m about the mount, world frame).
  Wrench RidingBase(const Sample& s) {
    const mjModel* m = run_->model.get();
    mjData* d = scratch_.get();
    mju_copy(d->qpos, s.data->qpos, m->nq);
    mju_copy(d->qvel, s.data->qvel, m->nv);
    mju_copy(d->qacc, s.data->qacc, m->nv);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_rnePostConstraint(m, d);  // cacc from qacc
    const int b = run_->arm.base_body;
    mjtNum acc[6];
    mj_objectAcceleration(m, d, mjOBJ_BODY, b, acc, 0);  // at the centre of mass, world axes
    const Eigen::Vector3d f = -m->body_mass[b] * Eigen::Map<const Eigen::Vector3d>(acc + 3);
    const Eigen::Vector3d r =
        Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b) -
        Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * run_->arm.mount_site);
    Wrench out;
    out.force = f;
    out.moment = r.cross(f);
    return out;
  }
};

}  // namespace basereact

#endif  // BASEREACT_TESTS_MOMENTUM_CHECK_H_
