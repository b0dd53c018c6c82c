// Rigid-body inertia for realism: knowledge errors that keep every body physical, and a payload
// rigidly grasped at the tip.
//
// Knowledge errors are drawn in the log-Cholesky parametrization of the pseudo-inertia
// (Rucker & Wensing, "Smooth Parameterization of Rigid-Body Inertia", IEEE RA-L 7(2), 2022):
// the 4x4 pseudo-inertia J = [Sigma h; h' m] (Sigma = 0.5 tr(I) 1 - I about the body frame's
// origin, h = m c) is J = U U' with U = e^alpha [[e^d1 s12 s13 t1]; [0 e^d2 s23 t2];
// [0 0 e^d3 t3]; [0 0 0 1]]. Every real vector (alpha, d, s, t) gives J > 0, i.e. m > 0 and
// principal moments meeting the triangle inequality strictly; t is the centre of mass. Errors
// are added to those parameters: mass (alpha), centre of mass (t) and shape (d, s). The paper's
// links (0.001, 0.75, 0.75 kg m^2) sit at the triangle inequality's boundary, where independent
// per-axis errors of the principal moments break it in almost every draw: with 5% errors,
// I1 + I2 < I3 and I1 + I3 < I2 each happen in about 49% of the draws, and exclusively, so
// about 98.5% of such bodies are not physical (and the MuJoCo compiler rejects them).
#ifndef BASEREACT_REALISM_INERTIA_H_
#define BASEREACT_REALISM_INERTIA_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "model/arm.h"
#include "realism/random.h"
#include "realism/realism.h"

namespace basereact {

// A body's mass properties in its own frame: mass (kg), centre of mass (m), rotational inertia
// about the centre of mass (kg m^2, symmetric).
struct RigidBodyInertia {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// The parameters of U above, in the body frame: m = e^{2 alpha} (alpha = ln(m / 1 kg) / 2);
// [[e^d1 s12 s13]; [0 e^d2 s23]; [0 0 e^d3]] = F, the upper triangular factor of
// Sigma_c / m = F F' (Sigma_c = 0.5 tr(I_c) 1 - I_c, the second moment about the CoM; e^d_i and
// s_ij in m); t = the CoM (m).
struct LogCholeskyInertia {
  double alpha = 0;
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  double s12 = 0, s23 = 0, s13 = 0;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// Body `body` of `m` (body_mass, body_ipos, body_iquat, body_inertia) in the body frame.
RigidBodyInertia BodyInertia(const mjModel* m, int body);

// Writes `inertia` into body `body` of `m`: principal moments and axes (body_inertia,
// body_iquat, a proper rotation), body_ipos, body_mass. A diagonal inertia keeps the identity
// axes and its order of moments; otherwise the moments are ascending. RunError for a negative
// or non-finite mass, a non-finite CoM or inertia, or a principal moment below -1e-12 of the
// largest (rounding below 0 is clipped to 0). Call SetModelConstants afterwards.
void SetBodyInertia(mjModel* m, int body, const RigidBodyInertia& inertia);

// Recomputes the fields of `m` derived from the bodies' inertia (mj_setConst at qpos0 with a
// temporary mjData: body_subtreemass, the invweights, the statistics). RunError on a MuJoCo error.
void SetModelConstants(mjModel* m);

Eigen::Matrix4d PseudoInertia(const RigidBodyInertia& b);
// Inverse pair; ToLogCholesky throws RunError when J is not positive definite (a body with zero
// mass or a principal moment on the triangle inequality's boundary).
LogCholeskyInertia ToLogCholesky(const RigidBodyInertia& b);
RigidBodyInertia FromLogCholesky(const LogCholeskyInertia& p);

// Physical: m > 0, everything finite, inertia symmetric (within `tolerance` + 1e-12 of its
// largest entry) with principal moments >= 0 obeying the triangle inequality (within
// `tolerance`, kg m^2).
bool IsPhysical(const RigidBodyInertia& b, double tolerance = 0);

// One draw of what a nominal model believes about body `truth` (knowledge errors above):
//  - mass: alpha += mass_sigma / 2 N(0,1): the mass scales by e^{mass_sigma N} (about
//    1 + mass_sigma N), the rotational inertia with it, the CoM stays;
//  - centre of mass: t_i += com_sigma r_g N(0,1), r_g = sqrt(tr(I_c) / (2 m)) the radius of
//    gyration (the rms distance of the mass from its CoM, m);
//  - shape: the factor F = [[e^d1 s12 s13]; [0 e^d2 s23]; [0 0 e^d3]] (Sigma_c / m = F F')
//    becomes F V, V = [[e^n1 v12 v13]; [0 e^n2 v23]; [0 0 e^n3]] with n_i = inertia_sigma / 2
//    N(0,1) and v_ij = inertia_sigma / sqrt(2) N(0,1): d_i += n_i, and for a body whose
//    principal axes are the frame's, s_ij += e^{d_i} v_ij. To first order Sigma_c becomes
//    Sigma_c + inertia_sigma F G F' with G a symmetric Gaussian matrix of the orthogonal ensemble
//    (diagonal variance 1, off-diagonal 1/2), whose law does not change under rotations: the
//    error does not depend on the body frame's orientation, each principal second moment has a
//    relative sigma of inertia_sigma, and the principal axes i, j tilt towards each other by
//    about inertia_sigma / sqrt(2) sqrt(Sigma_j / Sigma_i) (rad) when the principal second
//    moments (of Sigma_c) are far apart, Sigma_i >> Sigma_j.
// Ten N(0,1) are drawn from `rng` in the order alpha, t1..t3, n1..n3, v12, v13, v23, whatever
// the sigmas (switching one error on does not change another's draws). A body with mass whose
// pseudo-inertia is only semidefinite (on the triangle inequality's boundary: a thin disk such
// as the reaction wheels, I_axial = I_1 + I_2; or a point mass), where the parameters do not
// exist, gets the same errors with the symmetric square root of Sigma_c / m as F: it stays on
// the boundary (physical within rounding, i.e. IsPhysical with a tolerance of ~1e-14 of its
// trace). When all three sigmas are 0, or the body is massless or not physical, `truth` is
// returned as is (bit for bit) and nothing is drawn.
RigidBodyInertia DrawKnowledgeError(const RigidBodyInertia& truth, const KnowledgeSettings& k,
                                    Rng* rng);

// The two rigidly joined, in their common frame (parallel-axis theorem). Two massless bodies
// give a massless body at the origin with the sum of their rotational inertias.
RigidBodyInertia Combine(const RigidBodyInertia& a, const RigidBodyInertia& b);

// The nominal model's bodies: every body below the world with mass > 0 gets DrawKnowledgeError
// from the stream "knowledge/<body name>" ("knowledge/body<id>" when unnamed) of `seed` (a body's
// draw does not depend on the model around it, so the planner's arm-alone model and the
// compensated model agree on shared bodies), then every arm link (the link1 subtree) has its
// mass and principal moments scaled by 1 + mass_bias (CoM and axes kept). Massless bodies are
// left untouched. Then SetModelConstants. With all sigmas 0 and mass_bias 0 nothing is touched
// (the model stays bit-identical, constants included).
void ApplyKnowledgeErrors(mjModel* m, const ArmIndex& arm, const KnowledgeSettings& k,
                          std::uint64_t seed);

// The mass of the arm's links (kg): the bodies of the link1 subtree (a compensated model's
// devices on the base and its second arm are not in it).
double ArmMass(const mjModel* m, const ArmIndex& arm);

// Adds `fraction` of the payload (mass and inertia; CoM as given) to the body of the ee site:
// the payload's frame is the site's (site_pos, site_quat in that body's frame); combined with the
// body's own inertia (Combine). Then SetModelConstants. Nothing when mass_kg = 0 or fraction = 0.
// InputError when com_m or inertia_kgm2 has not 3 numbers.
void AttachPayload(mjModel* m, const ArmIndex& arm, const PayloadSettings& payload,
                   double fraction);

}  // namespace basereact

#endif  // BASEREACT_REALISM_INERTIA_H_
