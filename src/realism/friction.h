/// \file
/// Joint friction at an RK4 stage, solved without MuJoCo's constraint pipeline.
///
/// MuJoCo models a dof's Coulomb friction (`frictionloss` F) as a soft constraint row: the row's
/// force f is what minimizes, over the box |f_i| <= F_i, the dual of MuJoCo's primal problem,
///
///   1/2 f^T (A + R) f + f^T (J a0 - aref),   A = J M^-1 J^T,
///
/// with a0 the acceleration without friction, R the row's regularizer (efc_R) and aref = -B J v
/// its reference acceleration (efc_aref: a friction row has no position term). The acceleration is
/// then a0 + M^-1 J^T f. A dof row's J is a unit row, so A is a principal block of M^-1 and the
/// problem has one unknown per dof with friction: a few, solved here exactly by a primal-dual
/// active set, warm-started from the previous stage.
///
/// StageFriction reads the rows (dofs, F, R, B) from a forward pass of the truth model, in which
/// MuJoCo solved them, and then corrects the acceleration of forward passes of the same model with
/// frictionloss disabled (mjDSBL_FRICTIONLOSS): a tick's forward pass (Forward, sensors after the
/// correction) and the stages of the RK4 step that follows (sim/integration.h). In MuJoCo 2.2.2 a
/// dof row's R and B depend on the model only (dof_invweight0, solref, solimp, the timestep), so
/// the rows are read once per run (Init). It agrees with MuJoCo's solve to rounding
/// (tests/realism/friction_test.cc). It declines what it does not solve: tendon friction, or any
/// other constraint row (a joint limit, a contact, an equality), for which the caller keeps
/// MuJoCo's.
#ifndef BASEREACT_REALISM_FRICTION_H_
#define BASEREACT_REALISM_FRICTION_H_

#include <mujoco/mujoco.h>

#include <vector>

namespace basereact {

/// The frictionloss rows of a forward pass and their solve at the stages that follow it.
class StageFriction {
 public:
  /// Whether m has dof friction for StageFriction to solve: RK4, frictionloss on some dof, none
  /// on a tendon, and neither friction nor constraints disabled.
  static bool Applies(const mjModel* m);

  /// Reads the friction rows from a forward pass of the truth at its reference configuration
  /// (qpos0, at rest), the forces' warm start zero.
  /// \param[in] m  the truth model, friction enabled
  /// \param[in,out] scratch  data of m for that pass (reset: its state is overwritten)
  /// \return false as Read
  bool Init(const mjModel* m, mjData* scratch);

  /// Reads the friction rows of a forward pass (mj_forward) of the truth model.
  /// \param[in] m  the truth model, friction enabled
  /// \param[in] d  its data after the forward pass
  /// \return false if the pass has a constraint row other than dof friction: the stages then
  ///         need MuJoCo's solve
  bool Read(const mjModel* m, const mjData* d);

  /// Adds the friction to one stage's forward pass: solves the rows read last at d's state, adds
  /// M^-1 J^T f to d->qacc (and J^T f to d->qfrc_constraint), and keeps f as the next warm start.
  /// \param[in] stage  the truth model with mjDSBL_FRICTIONLOSS
  /// \param[in,out] d  its data after mj_forwardSkip (mass matrix factorized, qacc without
  ///                   friction); qacc, qacc_warmstart and qfrc_constraint are updated
  /// \return false if the pass has constraint rows of its own or the active set did not settle
  bool Correct(const mjModel* stage, mjData* d);

  /// A forward pass of the truth, as mj_forward(truth, d) makes it to rounding: the pass of the
  /// model without frictionloss (mj_forwardSkip, no sensors), Correct, then the sensors.
  /// \param[in] stage  the truth model with mjDSBL_FRICTIONLOSS
  /// \param[in,out] d  its data (the state set); the whole forward pass, sensordata included
  /// \return false as Correct: d then holds the pass without friction, and the caller must make
  ///         the truth's own
  bool Forward(const mjModel* stage, mjData* d);

  /// The friction forces of the last solve (N or N m, one per row read).
  const std::vector<mjtNum>& force() const { return force_; }

 private:
  bool SolveBox();

  std::vector<int> dof_;                 // the dof of each row
  std::vector<mjtNum> limit_, R_, B_;    // F, the regularizer, the reference damping
  std::vector<mjtNum> force_;            // the solution (and the next warm start)
  std::vector<int> state_, free_;        // -1 at -F, 0 inside, +1 at +F; the free rows
  std::vector<mjtNum> unit_, minv_;      // J (n x nv) and M^-1 J^T (its rows)
  std::vector<mjtNum> H_, g_, L_, rhs_;  // A + R (n x n), J a0 - aref, a Cholesky factor
};

}  // namespace basereact

#endif  // BASEREACT_REALISM_FRICTION_H_
