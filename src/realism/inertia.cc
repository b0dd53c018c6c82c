#include "realism/inertia.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "model/model.h"
#include "sys/errors.h"

namespace basereact {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// MuJoCo's row-major 3x3 of a unit quaternion (w x y z).
Matrix3d QuatToMatrix(const mjtNum quat[4]) {
  mjtNum rowmajor[9];
  mju_quat2Mat(rowmajor, quat);
  Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = rowmajor[3 * i + j];
  }
  return r;
}

// A = U U' with U upper triangular and a positive diagonal (the reversed Cholesky factor);
// nullopt when A is not positive definite. Reversing rows and columns (P A P, P the exchange
// matrix) turns the lower factor of P A P into the upper factor of A.
std::optional<Matrix3d> UpperCholesky(const Matrix3d& a) {
  Matrix3d p = Matrix3d::Zero();
  p(0, 2) = p(1, 1) = p(2, 0) = 1;
  Eigen::LLT<Matrix3d> llt(p * a * p);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Matrix3d lower = llt.matrixL();
  const Matrix3d upper = p * lower * p;
  if (!upper.allFinite() || !(upper.diagonal().array() > 0).all()) return std::nullopt;
  return upper;
}

// The upper triangular factor of the parameters without e^alpha: [[e^d1 s12 s13];
// [0 e^d2 s23]; [0 0 e^d3]] (m), so that Sigma_c / m = F F', Sigma_c the second moment about
// the centre of mass.
Matrix3d ShapeFactor(const LogCholeskyInertia& p) {
  Matrix3d f;
  f << std::exp(p.d(0)), p.s12, p.s13, 0, std::exp(p.d(1)), p.s23, 0, 0, std::exp(p.d(2));
  return f;
}

void SetShapeFactor(const Matrix3d& f, LogCholeskyInertia* p) {
  p->d = f.diagonal().array().log();
  p->s12 = f(0, 1);
  p->s13 = f(0, 2);
  p->s23 = f(1, 2);
}

std::optional<LogCholeskyInertia> TryLogCholesky(const RigidBodyInertia& b) {
  if (!(b.mass > 0) || !std::isfinite(b.mass) || !b.com.allFinite()) return std::nullopt;
  const Matrix3d ic = 0.5 * (b.inertia + b.inertia.transpose());
  const Matrix3d sigma_c = 0.5 * ic.trace() * Matrix3d::Identity() - ic;
  const auto factor = UpperCholesky(sigma_c / b.mass);
  if (!factor) return std::nullopt;
  LogCholeskyInertia p;
  p.alpha = 0.5 * std::log(b.mass);
  SetShapeFactor(*factor, &p);
  p.t = b.com;
  return p;
}

bool AllSigmasZero(const KnowledgeSettings& k) {
  return k.mass_sigma == 0 && k.com_sigma == 0 && k.inertia_sigma == 0;
}

// The ten N(0,1) of one draw, scaled by the sigmas, in a fixed order (alpha; t1..t3; n1..n3;
// v12, v13, v23) whatever the sigmas, so that switching one kind of error on does not change
// the draws of another.
struct DrawnErrors {
  double alpha = 0;                       // added to alpha
  Vector3d com = Vector3d::Zero();        // added to t (m)
  Matrix3d shape = Matrix3d::Identity();  // V: the shape factor F becomes F V
};

DrawnErrors DrawErrors(const RigidBodyInertia& truth, const KnowledgeSettings& k, Rng* rng) {
  DrawnErrors e;
  const double gyration_radius = std::sqrt(std::max(0.0, truth.inertia.trace()) / (2 * truth.mass));
  e.alpha = k.mass_sigma / 2 * rng->Normal();
  for (int i = 0; i < 3; ++i) e.com(i) = k.com_sigma * gyration_radius * rng->Normal();
  for (int i = 0; i < 3; ++i) e.shape(i, i) = std::exp(k.inertia_sigma / 2 * rng->Normal());
  const double off = k.inertia_sigma / std::sqrt(2.0);
  e.shape(0, 1) = off * rng->Normal();
  e.shape(0, 2) = off * rng->Normal();
  e.shape(1, 2) = off * rng->Normal();
  return e;
}

// A body with mass whose Sigma_c is only semidefinite (a flat or a linear mass distribution: a
// thin disk such as the reaction wheels, whose axial moment is the sum of the other two; or a
// point mass), where the log-Cholesky parameters do not exist (some d_i = -infinity): the same
// errors with the symmetric square root F = Q Lambda^{1/2} of Sigma_c / m in place of the
// Cholesky factor (the same law to first order, the error being frame independent). Sigma_c
// keeps its null directions: a thin disk stays thin. nullopt when Sigma_c is not semidefinite.
std::optional<RigidBodyInertia> DrawSemidefinite(const RigidBodyInertia& truth,
                                                 const KnowledgeSettings& k, Rng* rng) {
  const Matrix3d ic = 0.5 * (truth.inertia + truth.inertia.transpose());
  const Matrix3d sigma_c = (0.5 * ic.trace() * Matrix3d::Identity() - ic) / truth.mass;
  Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(sigma_c);
  const Vector3d l = eigen.eigenvalues();
  if (l(0) < -1e-12 * std::abs(l(2))) return std::nullopt;
  const Matrix3d f = eigen.eigenvectors() * l.cwiseMax(0).cwiseSqrt().asDiagonal();
  const DrawnErrors e = DrawErrors(truth, k, rng);
  RigidBodyInertia b;
  b.mass = truth.mass * std::exp(2 * e.alpha);
  b.com = truth.com + e.com;
  const Matrix3d drawn = f * e.shape;
  const Matrix3d drawn_sigma_c = b.mass * (drawn * drawn.transpose());
  b.inertia = drawn_sigma_c.trace() * Matrix3d::Identity() - drawn_sigma_c;
  return b;
}

// The draw of DrawKnowledgeError; nullopt when the body is left as it is.
std::optional<RigidBodyInertia> TryDraw(const RigidBodyInertia& truth, const KnowledgeSettings& k,
                                        Rng* rng) {
  if (AllSigmasZero(k)) return std::nullopt;
  if (!(truth.mass > 0) || !std::isfinite(truth.mass) || !truth.com.allFinite() ||
      !truth.inertia.allFinite()) {
    return std::nullopt;
  }
  auto p = TryLogCholesky(truth);
  if (!p) return DrawSemidefinite(truth, k, rng);
  const DrawnErrors e = DrawErrors(truth, k, rng);
  p->alpha += e.alpha;
  p->t += e.com;
  SetShapeFactor(ShapeFactor(*p) * e.shape, &*p);
  return FromLogCholesky(*p);
}

}  // namespace

RigidBodyInertia BodyInertia(const mjModel* m, int body) {
  RigidBodyInertia b;
  b.mass = m->body_mass[body];
  b.com = Vector3d(m->body_ipos[3 * body], m->body_ipos[3 * body + 1], m->body_ipos[3 * body + 2]);
  const Matrix3d r = QuatToMatrix(m->body_iquat + 4 * body);
  const Vector3d moments(m->body_inertia[3 * body], m->body_inertia[3 * body + 1],
                         m->body_inertia[3 * body + 2]);
  b.inertia = r * moments.asDiagonal() * r.transpose();
  return b;
}

void SetBodyInertia(mjModel* m, int body, const RigidBodyInertia& inertia) {
  if (!(inertia.mass >= 0) || !std::isfinite(inertia.mass) || !inertia.com.allFinite() ||
      !inertia.inertia.allFinite()) {
    throw RunError("SetBodyInertia: body " + ObjectName(m, mjOBJ_BODY, body) +
                   ": mass, centre of mass or inertia not finite or negative");
  }
  const Matrix3d ic = 0.5 * (inertia.inertia + inertia.inertia.transpose());
  Vector3d moments = ic.diagonal();
  Matrix3d axes = Matrix3d::Identity();
  const bool diagonal = ic(0, 1) == 0 && ic(0, 2) == 0 && ic(1, 2) == 0;
  if (!diagonal) {  // a diagonal inertia keeps the identity frame and its order of moments
    Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(ic);
    moments = eigen.eigenvalues();
    axes = eigen.eigenvectors();
    if (axes.determinant() < 0) axes.col(0) *= -1;  // a proper rotation
  }
  const double rounding = 1e-12 * moments.cwiseAbs().maxCoeff();
  if (moments.minCoeff() < -rounding) {
    throw RunError("SetBodyInertia: body " + ObjectName(m, mjOBJ_BODY, body) +
                   ": negative principal moment of inertia");
  }
  mjtNum rowmajor[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rowmajor[3 * i + j] = axes(i, j);
  }
  mjtNum quat[4];
  mju_mat2Quat(quat, rowmajor);
  mju_normalize4(quat);
  m->body_mass[body] = inertia.mass;
  for (int i = 0; i < 3; ++i) {
    m->body_ipos[3 * body + i] = inertia.com(i);
    m->body_inertia[3 * body + i] = std::max(0.0, moments(i));  // rounding below 0 clipped
  }
  for (int i = 0; i < 4; ++i) m->body_iquat[4 * body + i] = quat[i];
}

void SetModelConstants(mjModel* m) {
  DataPtr d = MakeData(m);
  mjData* data = d.get();
  MujocoGuarded("mj_setConst", [m, data] { mj_setConst(m, data); });
}

Eigen::Matrix4d PseudoInertia(const RigidBodyInertia& b) {
  // Sigma = Sigma_c + m c c' (the second moment about the body frame's origin), Sigma_c =
  // 0.5 tr(I_c) 1 - I_c; equivalently 0.5 tr(I_o) 1 - I_o with I_o the inertia about the origin.
  const Matrix3d ic = 0.5 * (b.inertia + b.inertia.transpose());
  const Matrix3d sigma =
      0.5 * ic.trace() * Matrix3d::Identity() - ic + b.mass * b.com * b.com.transpose();
  Eigen::Matrix4d j;
  j.topLeftCorner<3, 3>() = sigma;
  j.topRightCorner<3, 1>() = b.mass * b.com;
  j.bottomLeftCorner<1, 3>() = b.mass * b.com.transpose();
  j(3, 3) = b.mass;
  return j;
}

LogCholeskyInertia ToLogCholesky(const RigidBodyInertia& b) {
  auto p = TryLogCholesky(b);
  if (!p) {
    throw RunError("ToLogCholesky: the pseudo-inertia is not positive definite (mass " +
                   std::to_string(b.mass) +
                   " kg; zero mass or principal moments on the triangle inequality)");
  }
  return *p;
}

RigidBodyInertia FromLogCholesky(const LogCholeskyInertia& p) {
  RigidBodyInertia b;
  b.mass = std::exp(2 * p.alpha);
  b.com = p.t;
  const Matrix3d f = ShapeFactor(p);
  const Matrix3d sigma_c = b.mass * (f * f.transpose());
  b.inertia = sigma_c.trace() * Matrix3d::Identity() - sigma_c;
  return b;
}

bool IsPhysical(const RigidBodyInertia& b, double tolerance) {
  if (!(b.mass > 0) || !std::isfinite(b.mass) || !b.com.allFinite() || !b.inertia.allFinite()) {
    return false;
  }
  const double scale = b.inertia.cwiseAbs().maxCoeff();
  const double asymmetry = (b.inertia - b.inertia.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > tolerance + 1e-12 * scale) return false;
  Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(0.5 * (b.inertia + b.inertia.transpose()),
                                                Eigen::EigenvaluesOnly);
  const Vector3d l = eigen.eigenvalues();  // ascending
  return l(0) >= -tolerance && l(0) + l(1) >= l(2) - tolerance;
}

RigidBodyInertia DrawKnowledgeError(const RigidBodyInertia& truth, const KnowledgeSettings& k,
                                    Rng* rng) {
  return TryDraw(truth, k, rng).value_or(truth);
}

RigidBodyInertia Combine(const RigidBodyInertia& a, const RigidBodyInertia& b) {
  RigidBodyInertia c;
  c.mass = a.mass + b.mass;
  c.inertia = a.inertia + b.inertia;
  if (c.mass == 0) return c;  // two massless bodies: their rotational inertia only
  c.com = (a.mass * a.com + b.mass * b.com) / c.mass;
  for (const RigidBodyInertia* part : {&a, &b}) {
    const Vector3d r = part->com - c.com;
    c.inertia += part->mass * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
  }
  return c;
}

void ApplyKnowledgeErrors(mjModel* m, const ArmIndex& arm, const KnowledgeSettings& k,
                          std::uint64_t seed) {
  const bool draws = !AllSigmasZero(k);
  if (!draws && k.mass_bias == 0) return;  // the model as it is, bit for bit
  const double scale = 1 + k.mass_bias;
  for (int b = 1; b < m->nbody; ++b) {
    if (!(m->body_mass[b] > 0)) continue;  // massless bodies are left untouched
    if (draws) {
      Rng rng(seed, "knowledge/" + ObjectName(m, mjOBJ_BODY, b));
      if (auto drawn = TryDraw(BodyInertia(m, b), k, &rng)) SetBodyInertia(m, b, *drawn);
    }
    if (k.mass_bias != 0 && InSubtree(m, b, arm.link1_body)) {
      m->body_mass[b] *= scale;
      for (int i = 0; i < 3; ++i) m->body_inertia[3 * b + i] *= scale;
    }
  }
  SetModelConstants(m);
}

double ArmMass(const mjModel* m, const ArmIndex& arm) {
  double mass = 0;
  for (int b = 0; b < m->nbody; ++b) {
    if (InSubtree(m, b, arm.link1_body)) mass += m->body_mass[b];
  }
  return mass;
}

void AttachPayload(mjModel* m, const ArmIndex& arm, const PayloadSettings& payload,
                   double fraction) {
  if (payload.mass_kg == 0 || fraction == 0) return;
  if (payload.com_m.size() != 3 || payload.inertia_kgm2.size() != 3) {
    throw InputError("realism.payload: com_m and inertia_kgm2 must have 3 numbers");
  }
  const int site = arm.ee_site;
  const int body = m->site_bodyid[site];
  const Matrix3d r = QuatToMatrix(m->site_quat + 4 * site);  // site frame -> body frame
  const Vector3d site_pos(m->site_pos[3 * site], m->site_pos[3 * site + 1],
                          m->site_pos[3 * site + 2]);
  const Vector3d com(payload.com_m[0], payload.com_m[1], payload.com_m[2]);
  const Vector3d moments(payload.inertia_kgm2[0], payload.inertia_kgm2[1], payload.inertia_kgm2[2]);
  RigidBodyInertia added;
  added.mass = fraction * payload.mass_kg;
  added.com = site_pos + r * com;
  added.inertia = fraction * (r * moments.asDiagonal() * r.transpose());
  SetBodyInertia(m, body, Combine(BodyInertia(m, body), added));
  SetModelConstants(m);
}

}  // namespace basereact
