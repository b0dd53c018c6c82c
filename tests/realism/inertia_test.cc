// Rigid-body inertia for realism (realism/inertia.h): the log-Cholesky parametrization of the
// pseudo-inertia, the model round trip, knowledge errors (their statistics, their seeds, their
// bias) and the payload.
#include "realism/inertia.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "model/arm.h"
#include "model/model.h"
#include "realism/random.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The paper's standard link: 1 kg, CoM at (0.5, 0, 0) m, diag(0.001, 0.75, 0.75) kg m^2.
RigidBodyInertia PaperLink() {
  RigidBodyInertia b;
  b.mass = 1;
  b.com = Vector3d(0.5, 0, 0);
  b.inertia = Vector3d(0.001, 0.75, 0.75).asDiagonal();
  return b;
}

Matrix3d Rotation(double angle, const Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// `b` turned by `r` about the body frame's origin.
RigidBodyInertia Rotated(const RigidBodyInertia& b, const Matrix3d& r) {
  RigidBodyInertia out = b;
  out.com = r * b.com;
  out.inertia = r * b.inertia * r.transpose();
  return out;
}

// Largest entry-wise difference relative to the largest entry of `expected`.
double RelativeError(const Matrix3d& actual, const Matrix3d& expected) {
  return (actual - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
}

void ExpectSameBody(const RigidBodyInertia& actual, const RigidBodyInertia& expected,
                    double tolerance) {
  EXPECT_NEAR(actual.mass, expected.mass, tolerance * expected.mass);
  EXPECT_LE((actual.com - expected.com).norm(), tolerance * std::max(1.0, expected.com.norm()));
  EXPECT_LE(RelativeError(actual.inertia, expected.inertia), tolerance);
}

std::vector<RigidBodyInertia> SampleBodies() {
  RigidBodyInertia general;  // a solid of no symmetry, principal axes turned, CoM off-axis
  general.mass = 3.7;
  general.com = Vector3d(-0.2, 0.31, 0.05);
  general.inertia = Rotation(0.7, Vector3d(1, -2, 0.5)) * Vector3d(0.02, 0.05, 0.06).asDiagonal() *
                    Rotation(0.7, Vector3d(1, -2, 0.5)).transpose();
  RigidBodyInertia small;  // small and heavy: a proof mass
  small.mass = 10;
  small.com = Vector3d(0, 0, 0);
  small.inertia = Vector3d(0.02, 0.02, 0.02).asDiagonal();
  return {PaperLink(), Rotated(PaperLink(), Rotation(1.1, Vector3d(0.3, 1, -0.4))), general, small};
}

TEST(InertiaLogCholesky, RoundTripReproducesMassComAndInertia) {
  for (const RigidBodyInertia& b : SampleBodies()) {
    const LogCholeskyInertia p = ToLogCholesky(b);
    EXPECT_NEAR(p.alpha, 0.5 * std::log(b.mass), 1e-15);
    EXPECT_EQ(p.t, b.com);  // t is the centre of mass
    // 1e-12 relative: a handful of roundings, with the cancellation of tr(Sigma) - Sigma_ii
    // on the rod's small moment (0.001 out of 0.75) costing about three decimal digits.
    ExpectSameBody(FromLogCholesky(p), b, 1e-12);
  }
}

TEST(InertiaLogCholesky, ParametersFactorThePseudoInertia) {
  for (const RigidBodyInertia& b : SampleBodies()) {
    const LogCholeskyInertia p = ToLogCholesky(b);
    Eigen::Matrix4d u;
    u << std::exp(p.d(0)), p.s12, p.s13, p.t(0),  //
        0, std::exp(p.d(1)), p.s23, p.t(1),       //
        0, 0, std::exp(p.d(2)), p.t(2),           //
        0, 0, 0, 1;
    u *= std::exp(p.alpha);
    const Eigen::Matrix4d j = PseudoInertia(b);
    EXPECT_LE((u * u.transpose() - j).cwiseAbs().maxCoeff(), 1e-12 * j.cwiseAbs().maxCoeff());
  }
  // The paper's link by hand: Sigma = 0.5 tr(I_o) 1 - I_o about the origin, with I_o the
  // inertia about the origin = diag(0.001, 1.0, 1.0): Sigma = diag(0.9995, 0.0005, 0.0005).
  const Eigen::Matrix4d j = PseudoInertia(PaperLink());
  EXPECT_NEAR(j(0, 0), 0.9995, 1e-15);
  EXPECT_NEAR(j(1, 1), 0.0005, 1e-15);
  EXPECT_NEAR(j(2, 2), 0.0005, 1e-15);
  EXPECT_EQ(j(0, 3), 0.5);
  EXPECT_EQ(j(3, 3), 1.0);
}

TEST(InertiaLogCholesky, EveryParameterVectorIsPhysical) {
  Rng rng(1, "test/parameters");
  for (int i = 0; i < 1000; ++i) {
    LogCholeskyInertia p;
    p.alpha = 2 * rng.Normal();
    for (int k = 0; k < 3; ++k) {
      p.d(k) = 2 * rng.Normal();
      p.t(k) = rng.Normal();
    }
    p.s12 = rng.Normal();
    p.s13 = rng.Normal();
    p.s23 = rng.Normal();
    const RigidBodyInertia b = FromLogCholesky(p);
    ASSERT_TRUE(IsPhysical(b)) << "draw " << i;
  }
}

TEST(InertiaLogCholesky, RejectsWhatIsNotPositiveDefinite) {
  RigidBodyInertia massless;
  EXPECT_THROW(ToLogCholesky(massless), RunError);
  RigidBodyInertia rod = PaperLink();  // Ixx = 0: on the triangle inequality's boundary
  rod.inertia(0, 0) = 0;
  EXPECT_THROW(ToLogCholesky(rod), RunError);
  EXPECT_TRUE(IsPhysical(rod));  // physical (semidefinite) all the same
  RigidBodyInertia broken = PaperLink();
  broken.inertia(2, 2) = 0.76;  // 0.001 + 0.75 < 0.76
  EXPECT_THROW(ToLogCholesky(broken), RunError);
  EXPECT_FALSE(IsPhysical(broken));
  EXPECT_TRUE(IsPhysical(broken, 0.01));
}

class InertiaModel : public MujocoTest {};

TEST_F(InertiaModel, BodyInertiaReadsTheModel) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  const RigidBodyInertia link1 = BodyInertia(m.get(), mj_name2id(m.get(), mjOBJ_BODY, "link1"));
  const RigidBodyInertia paper = PaperLink();
  EXPECT_EQ(link1.mass, paper.mass);
  EXPECT_EQ(link1.com, paper.com);
  EXPECT_EQ(link1.inertia, paper.inertia);
}

TEST_F(InertiaModel, SetBodyInertiaRoundTripsRotatedBodies) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  const int link2 = mj_name2id(m.get(), mjOBJ_BODY, "link2");
  // Half turns (trace -1: the quaternion's w is 0) as well as general rotations.
  const std::vector<Matrix3d> rotations = {
      Rotation(1.1, Vector3d(0.3, 1, -0.4)), Rotation(M_PI, Vector3d(1, 0, 0)),
      Rotation(M_PI, Vector3d(1, 1, 0)), Rotation(3.0, Vector3d(-0.2, 0.1, 1)),
      Rotation(0.4, Vector3d(0, 0, 1))};
  for (const RigidBodyInertia& body : SampleBodies()) {
    for (const Matrix3d& r : rotations) {
      const RigidBodyInertia b = Rotated(body, r);
      SetBodyInertia(m.get(), link2, b);
      const mjtNum* q = m->body_iquat + 4 * link2;
      EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1, 1e-15);
      const RigidBodyInertia back = BodyInertia(m.get(), link2);
      ExpectSameBody(back, b, 1e-12);
      // Read back from a non-identity iquat and written again: the same body.
      SetBodyInertia(m.get(), link2, back);
      ExpectSameBody(BodyInertia(m.get(), link2), b, 1e-12);
    }
  }
  // The turned rod: principal axes that are not the body's.
  const RigidBodyInertia turned = Rotated(PaperLink(), rotations[0]);
  SetBodyInertia(m.get(), link2, turned);
  EXPECT_LT(std::abs(m->body_iquat[4 * link2]), 0.99);
  ExpectSameBody(BodyInertia(m.get(), link2), turned, 1e-12);
  SetModelConstants(m.get());
}

TEST_F(InertiaModel, DiagonalInertiaKeepsItsFrame) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  ModelPtr original = CopyModel(m.get());
  for (int b = 1; b < m->nbody; ++b) SetBodyInertia(m.get(), b, BodyInertia(m.get(), b));
  for (int i = 0; i < 3 * m->nbody; ++i) {
    EXPECT_EQ(m->body_inertia[i], original->body_inertia[i]);
    EXPECT_EQ(m->body_ipos[i], original->body_ipos[i]);
  }
  for (int i = 0; i < 4 * m->nbody; ++i) EXPECT_EQ(m->body_iquat[i], original->body_iquat[i]);
}

TEST_F(InertiaModel, SetBodyInertiaRejectsNegativeMoments) {
  ModelPtr m = LoadModel(SourcePath("models/planar3_mounted.xml"));
  RigidBodyInertia b = PaperLink();
  b.inertia(0, 0) = -0.1;
  EXPECT_THROW(SetBodyInertia(m.get(), 2, b), RunError);
}

// Relative standard deviation and mean of `x`.
struct Moments {
  double mean = 0, std = 0;
};
Moments SampleMoments(const std::vector<double>& x) {
  Moments s;
  for (double v : x) s.mean += v;
  s.mean /= x.size();
  for (double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / (x.size() - 1));
  return s;
}

KnowledgeSettings Sigmas(double mass, double com, double inertia) {
  KnowledgeSettings k;
  k.mass_sigma = mass;
  k.com_sigma = com;
  k.inertia_sigma = inertia;
  return k;
}

constexpr int kDraws = 10000;

TEST(InertiaDraw, PaperLinkDrawsArePhysicalWithTheStatedSpread) {
  const RigidBodyInertia truth = PaperLink();
  const KnowledgeSettings k = Sigmas(0.05, 0.05, 0.05);
  Rng rng(42, "test/draws");
  std::vector<double> mass, iyy;
  Vector3d com_sum = Vector3d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    const RigidBodyInertia b = DrawKnowledgeError(truth, k, &rng);
    ASSERT_TRUE(IsPhysical(b)) << "draw " << i;
    mass.push_back(b.mass);
    com_sum += b.com;
    Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(b.inertia / b.mass);
    iyy.push_back(eigen.eigenvalues()(2));  // the largest moment per kg: its shape alone
  }
  // Mass: e^{0.05 N}, relative std sqrt(e^{0.0025} - 1) = 0.05003. The sample std of 10000
  // draws has a relative standard error of 1 / sqrt(2 * 10000) = 0.7%; 5% is 7 of them.
  const Moments m = SampleMoments(mass);
  EXPECT_NEAR(m.std / m.mean, 0.05, 0.05 * 0.05);
  EXPECT_NEAR(m.mean, std::exp(0.05 * 0.05 / 2), 4 * 0.05 / std::sqrt(kDraws));  // 4 std errors
  // CoM: t += 0.05 r_g N, r_g = sqrt(1.501 / 2) = 0.866 m, so the mean of 10000 has a standard
  // error of 0.05 * 0.866 / 100 = 4.3e-4 m per axis; 4 of them.
  const Vector3d com_mean = com_sum / kDraws;
  EXPECT_LE((com_mean - truth.com).cwiseAbs().maxCoeff(), 4 * 0.05 * 0.866 / std::sqrt(kDraws));
  // Shape: the largest moment per kg, 0.75 = Sigma_11 + Sigma_33 ~ Sigma_11, has a relative
  // sigma of about 0.05 (its second moment's); 10% covers the 0.7% standard error and the
  // share of Sigma_33 and of the off-diagonal terms.
  const Moments s = SampleMoments(iyy);
  EXPECT_NEAR(s.std / s.mean, 0.05, 0.05 * 0.1);
}

TEST(InertiaDraw, PerAxisErrorsOfThePrincipalMomentsAreMostlyNotPhysical) {
  // The contrast: independent N(0, 0.05) relative errors of (0.001, 0.75, 0.75). I1 + I2 < I3
  // when 0.75 * 0.05 (N3 - N2) > 0.001 (1 + 0.05 N1), i.e. N3 - N2 > 0.0267 (N3 - N2 ~ N(0, 2)):
  // probability 0.4925; I1 + I3 < I2 likewise; the two exclude each other, so 0.985 in all.
  // Bands of +-15% for each (the standard error of a proportion near 0.5 from 10000 draws is
  // 0.5%) and [0.97, 0.995] for the sum (standard error 0.12%).
  Rng rng(42, "test/per-axis");
  int first = 0, second = 0, not_physical = 0;
  for (int i = 0; i < kDraws; ++i) {
    Vector3d moments;
    const Vector3d nominal(0.001, 0.75, 0.75);
    for (int a = 0; a < 3; ++a) moments(a) = nominal(a) * (1 + 0.05 * rng.Normal());
    first += moments(0) + moments(1) < moments(2);
    second += moments(0) + moments(2) < moments(1);
    RigidBodyInertia b = PaperLink();
    b.inertia = moments.asDiagonal();
    not_physical += !IsPhysical(b);
  }
  EXPECT_GT(first, 0.35 * kDraws);
  EXPECT_LT(first, 0.65 * kDraws);
  EXPECT_GT(second, 0.35 * kDraws);
  EXPECT_LT(second, 0.65 * kDraws);
  EXPECT_EQ(not_physical, first + second);
  EXPECT_GT(not_physical, 0.97 * kDraws);
  EXPECT_LT(not_physical, 0.995 * kDraws);
}

TEST(InertiaDraw, EachSigmaChangesOnlyItsPart) {
  const RigidBodyInertia truth = Rotated(PaperLink(), Rotation(0.8, Vector3d(1, 2, 3)));
  {
    Rng rng(3, "test/mass");  // mass alone: the CoM stays, the inertia scales with the mass
    const RigidBodyInertia b = DrawKnowledgeError(truth, Sigmas(0.1, 0, 0), &rng);
    EXPECT_NE(b.mass, truth.mass);
    EXPECT_EQ(b.com, truth.com);
    EXPECT_LE(RelativeError(b.inertia / b.mass, truth.inertia / truth.mass), 1e-12);
  }
  {
    Rng rng(3, "test/com");  // CoM alone: mass and inertia about the CoM stay
    const RigidBodyInertia b = DrawKnowledgeError(truth, Sigmas(0, 0.1, 0), &rng);
    EXPECT_NEAR(b.mass, truth.mass, 1e-15);
    EXPECT_GT((b.com - truth.com).norm(), 1e-3);
    EXPECT_LE(RelativeError(b.inertia, truth.inertia), 1e-12);
  }
  {
    Rng rng(3, "test/shape");  // shape alone: mass and CoM stay
    const RigidBodyInertia b = DrawKnowledgeError(truth, Sigmas(0, 0, 0.1), &rng);
    EXPECT_NEAR(b.mass, truth.mass, 1e-15);
    EXPECT_EQ(b.com, truth.com);
    EXPECT_GT(RelativeError(b.inertia, truth.inertia), 1e-3);
  }
  {
    Rng rng(3, "test/none");  // nothing: the body bit for bit
    const RigidBodyInertia b = DrawKnowledgeError(truth, Sigmas(0, 0, 0), &rng);
    EXPECT_EQ(b.mass, truth.mass);
    EXPECT_EQ(b.com, truth.com);
    EXPECT_EQ(b.inertia, truth.inertia);
  }
  {
    Rng rng(3, "test/massless");  // massless: as it is
    const RigidBodyInertia massless;
    const RigidBodyInertia b = DrawKnowledgeError(massless, Sigmas(0.1, 0.1, 0.1), &rng);
    EXPECT_EQ(b.mass, 0);
    EXPECT_EQ(b.inertia, Matrix3d::Zero());
  }
}

TEST(InertiaDraw, ThinDiskStaysThin) {
  // A reaction wheel (models/*_devices.xml): 2 kg, diag(0.1, 0.05, 0.05), I_axial = I_1 + I_2
  // exactly, so the log-Cholesky parameters do not exist. It still gets errors of mass, CoM
  // and shape, and stays a flat disk (I_1 = I_2 + I_3 to rounding, 1e-14 of the trace).
  RigidBodyInertia wheel;
  wheel.mass = 2;
  wheel.inertia = Vector3d(0.1, 0.05, 0.05).asDiagonal();
  ASSERT_THROW(ToLogCholesky(wheel), RunError);
  Rng rng(9, "test/wheel");
  std::vector<double> mass;
  for (int i = 0; i < 1000; ++i) {
    const RigidBodyInertia b = DrawKnowledgeError(wheel, Sigmas(0.05, 0.05, 0.05), &rng);
    mass.push_back(b.mass);
    EXPECT_GT(b.com.norm(), 0);
    EXPECT_GT(RelativeError(b.inertia / b.mass, wheel.inertia / wheel.mass), 1e-4);
    Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(b.inertia, Eigen::EigenvaluesOnly);
    const Vector3d l = eigen.eigenvalues();
    ASSERT_NEAR(l(0) + l(1), l(2), 1e-14 * l.sum()) << "draw " << i;
    ASSERT_TRUE(IsPhysical(b, 1e-14 * l.sum())) << "draw " << i;
  }
  // Relative std 0.05; 1000 draws: standard error 2.2%, tolerance 10%.
  const Moments m = SampleMoments(mass);
  EXPECT_NEAR(m.std / m.mean, 0.05, 0.005);
}

TEST(InertiaDraw, ShapeErrorDoesNotDependOnTheBodyFrame) {
  // The same body described in two frames (the link along x, and turned) gets shape errors of
  // the same law: compare the mean and the spread of its smallest principal moment (0.001 kg
  // m^2, relative sigma about 0.05 / sqrt(2) = 0.035). Standard errors over 10000 draws: 0.035%
  // (mean), 0.7% (relative std). The law is the same to first order in the sigma only; the
  // second-order terms differ by about sigma^2 / 2 = 0.125% of the mean. Tolerances: 0.4% of the
  // mean, 6% of the std (measured: 0.16% and 0.01%). A frame-blind scale fails this: with
  // s_ij += sigma / 2 e^{mean d} N the spread differs by 17% between the two frames, and the
  // mean is biased by 0.5%.
  const RigidBodyInertia along = PaperLink();
  const RigidBodyInertia turned = Rotated(along, Rotation(1.0, Vector3d(1, 1, 1)));
  const KnowledgeSettings k = Sigmas(0, 0, 0.05);
  std::vector<double> smallest[2];
  for (int f = 0; f < 2; ++f) {
    Rng rng(5, f == 0 ? "test/along" : "test/turned");
    for (int i = 0; i < kDraws; ++i) {
      const RigidBodyInertia b = DrawKnowledgeError(f == 0 ? along : turned, k, &rng);
      Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(b.inertia, Eigen::EigenvaluesOnly);
      smallest[f].push_back(eigen.eigenvalues()(0));
    }
  }
  const Moments a = SampleMoments(smallest[0]), t = SampleMoments(smallest[1]);
  EXPECT_NEAR(t.mean, a.mean, 0.004 * a.mean);
  EXPECT_NEAR(t.std, a.std, 0.06 * a.std);
  EXPECT_NEAR(a.mean, 0.001, 0.004 * 0.001);
}

class InertiaApply : public MujocoTest {
 protected:
  struct Loaded {
    ModelPtr model;
    ArmIndex arm;
  };
  static Loaded Load(const std::string& name) {
    Loaded l{LoadModel(SourcePath("models/" + name + ".xml")), {}};
    l.arm = IndexArm(l.model.get());
    return l;
  }
  static KnowledgeSettings Flight() { return Sigmas(0.03, 0.03, 0.05); }
};

// Whether every body array (and the constants derived from them) is bit-identical.
bool SameBodies(const mjModel* a, const mjModel* b) {
  auto same = [&](const mjtNum* x, const mjtNum* y, int n) {
    return std::memcmp(x, y, sizeof(mjtNum) * n) == 0;
  };
  const int n = a->nbody;
  return a->nbody == b->nbody && same(a->body_mass, b->body_mass, n) &&
         same(a->body_ipos, b->body_ipos, 3 * n) && same(a->body_iquat, b->body_iquat, 4 * n) &&
         same(a->body_inertia, b->body_inertia, 3 * n) &&
         same(a->body_subtreemass, b->body_subtreemass, n) &&
         same(a->body_invweight0, b->body_invweight0, 2 * n) &&
         same(a->dof_invweight0, b->dof_invweight0, a->nv);
}

TEST_F(InertiaApply, SameSeedSameModelOtherSeedOtherMasses) {
  Loaded a = Load("planar3_mounted"), b = Load("planar3_mounted"), c = Load("planar3_mounted");
  ApplyKnowledgeErrors(a.model.get(), a.arm, Flight(), 7);
  ApplyKnowledgeErrors(b.model.get(), b.arm, Flight(), 7);
  ApplyKnowledgeErrors(c.model.get(), c.arm, Flight(), 8);
  EXPECT_TRUE(SameBodies(a.model.get(), b.model.get()));
  for (int body = 2; body < a.model->nbody; ++body) {  // the links
    EXPECT_NE(a.model->body_mass[body], 1.0);
    EXPECT_NE(a.model->body_mass[body], c.model->body_mass[body]);
  }
  // The constants follow: the base's subtree mass is the links' sum.
  const mjModel* m = a.model.get();
  EXPECT_NEAR(m->body_subtreemass[1], m->body_mass[2] + m->body_mass[3] + m->body_mass[4], 1e-12);
}

TEST_F(InertiaApply, NoErrorsNoChange) {
  for (const char* name : {"planar3_mounted", "spatial7_floating", "planar4_mounted_devices"}) {
    Loaded a = Load(name), truth = Load(name);
    ApplyKnowledgeErrors(a.model.get(), a.arm, KnowledgeSettings{}, 7);
    EXPECT_TRUE(SameBodies(a.model.get(), truth.model.get())) << name;
  }
}

TEST_F(InertiaApply, MassBiasScalesTheArmExactlyAfterTheDraw) {
  KnowledgeSettings bias;
  bias.mass_bias = 0.1;
  Loaded a = Load("planar3_floating"), truth = Load("planar3_floating");
  ApplyKnowledgeErrors(a.model.get(), a.arm, bias, 7);
  const mjModel* m = a.model.get();
  const mjModel* t = truth.model.get();
  for (int b = 1; b < m->nbody; ++b) {
    const bool link = InSubtree(m, b, a.arm.link1_body);
    const double scale = link ? 1 + 0.1 : 1;  // the base (100 kg) unchanged
    EXPECT_EQ(m->body_mass[b], t->body_mass[b] * scale) << b;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(m->body_inertia[3 * b + i], t->body_inertia[3 * b + i] * scale);
      EXPECT_EQ(m->body_ipos[3 * b + i], t->body_ipos[3 * b + i]);
    }
  }
  EXPECT_EQ(m->body_mass[a.arm.base_body], 100);
  EXPECT_NEAR(m->body_subtreemass[a.arm.base_body], 103.3, 1e-12);
  // With random errors the bias multiplies the drawn body: the same draw, times 1.1.
  Loaded drawn = Load("planar3_floating"), biased = Load("planar3_floating");
  KnowledgeSettings k = Flight();
  ApplyKnowledgeErrors(drawn.model.get(), drawn.arm, k, 7);
  k.mass_bias = 0.1;
  ApplyKnowledgeErrors(biased.model.get(), biased.arm, k, 7);
  for (int b = 1; b < m->nbody; ++b) {
    const bool link = InSubtree(m, b, a.arm.link1_body);
    EXPECT_EQ(biased.model->body_mass[b], drawn.model->body_mass[b] * (link ? 1.1 : 1)) << b;
  }
  EXPECT_NE(drawn.model->body_mass[a.arm.base_body], 100);  // the base drawn too
}

TEST_F(InertiaApply, ABodyGetsTheSameDrawInEveryModel) {
  Loaded arm = Load("planar3_mounted"), devices = Load("planar3_mounted_devices");
  ApplyKnowledgeErrors(arm.model.get(), arm.arm, Flight(), 11);
  ApplyKnowledgeErrors(devices.model.get(), devices.arm, Flight(), 11);
  for (const char* name : {"link1", "link2", "link3"}) {
    const int a = mj_name2id(arm.model.get(), mjOBJ_BODY, name);
    const int d = mj_name2id(devices.model.get(), mjOBJ_BODY, name);
    const RigidBodyInertia x = BodyInertia(arm.model.get(), a);
    const RigidBodyInertia y = BodyInertia(devices.model.get(), d);
    EXPECT_EQ(x.mass, y.mass) << name;
    EXPECT_EQ(x.com, y.com) << name;
    EXPECT_EQ(x.inertia, y.inertia) << name;
  }
  const int wheel = mj_name2id(devices.model.get(), mjOBJ_BODY, "wheel_x");
  EXPECT_NE(devices.model->body_mass[wheel], 2.0);  // the devices are drawn too
}

TEST_F(InertiaApply, StreamsAreNamedAfterTheBodies) {
  // A named body draws from "knowledge/<name>", an unnamed one from "knowledge/body<id>".
  ModelPtr model = LoadModelFromString(R"(<mujoco>
    <worldbody>
      <body name="base"><inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
        <site name="mount"/>
        <body name="link1"><joint name="j1" type="hinge" axis="0 0 1"/>
          <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
          <body pos="1 0 0"><joint name="j2" type="hinge" axis="0 0 1"/>
            <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
            <site name="ee" pos="1 0 0"/>
          </body>
        </body>
      </body>
    </worldbody>
    <actuator><motor joint="j1"/><motor joint="j2"/></actuator>
    <sensor><force name="mount_force" site="mount"/><torque name="mount_torque" site="mount"/>
    </sensor>
  </mujoco>)");
  mjModel* m = model.get();
  ASSERT_EQ(m->nbody, 4);
  ASSERT_EQ(mj_id2name(m, mjOBJ_BODY, 3), nullptr);
  const ArmIndex arm = IndexArm(m);
  const RigidBodyInertia link1 = BodyInertia(m, 2), unnamed = BodyInertia(m, 3);
  ApplyKnowledgeErrors(m, arm, Flight(), 5);
  Rng rng1(5, "knowledge/link1"), rng3(5, "knowledge/body3");
  const RigidBodyInertia expected1 = DrawKnowledgeError(link1, Flight(), &rng1);
  const RigidBodyInertia expected3 = DrawKnowledgeError(unnamed, Flight(), &rng3);
  ExpectSameBody(BodyInertia(m, 2), expected1, 1e-14);
  ExpectSameBody(BodyInertia(m, 3), expected3, 1e-14);
  EXPECT_NE(m->body_mass[2], m->body_mass[3]);
}

TEST_F(InertiaApply, MasslessBodiesUntouchedAndEveryModelRuns) {
  for (const char* name : {"spatial7_mounted", "spatial7_floating_balancing",
                           "planar5_mounted_devices", "planar4_floating_thrusters"}) {
    Loaded a = Load(name), truth = Load(name);
    ApplyKnowledgeErrors(a.model.get(), a.arm, Sigmas(0.2, 0.2, 0.2), 3);
    mjModel* m = a.model.get();
    const mjModel* t = truth.model.get();
    for (int b = 1; b < m->nbody; ++b) {
      if (t->body_mass[b] == 0) {
        EXPECT_EQ(m->body_mass[b], 0) << name << " body " << b;
        for (int i = 0; i < 3; ++i) EXPECT_EQ(m->body_inertia[3 * b + i], 0);
        for (int i = 0; i < 3; ++i) EXPECT_EQ(m->body_ipos[3 * b + i], t->body_ipos[3 * b + i]);
      } else {
        EXPECT_NE(m->body_mass[b], t->body_mass[b]) << name << " body " << b;
        // Thin disks (the wheels) stay on the boundary: physical within rounding.
        const RigidBodyInertia drawn = BodyInertia(m, b);
        EXPECT_TRUE(IsPhysical(drawn, 1e-14 * drawn.inertia.trace())) << name << " body " << b;
      }
    }
    DataPtr d = MakeData(m);
    for (int i = 0; i < 10; ++i) mj_step(m, d.get());  // MuJoCo warnings fail the test
    EXPECT_FALSE(DescribeWarnings(d.get()).has_value()) << name;
  }
}

TEST(InertiaCombine, TwoPointMassesByHand) {
  // 1 kg at (1, 0, 0) and 3 kg at (-1, 0, 0): CoM at -0.5; about it, I_yy = I_zz =
  // 1 * 1.5^2 + 3 * 0.5^2 = 3 (the reduced mass 3/4 times the distance 2 squared), I_xx = 0.
  RigidBodyInertia a, b;
  a.mass = 1;
  a.com = Vector3d(1, 0, 0);
  b.mass = 3;
  b.com = Vector3d(-1, 0, 0);
  b.inertia = Vector3d(0.1, 0.2, 0.3).asDiagonal();  // carried over as it is
  const RigidBodyInertia c = Combine(a, b);
  EXPECT_EQ(c.mass, 4);
  EXPECT_NEAR((c.com - Vector3d(-0.5, 0, 0)).norm(), 0, 1e-15);
  Matrix3d expected = Vector3d(0.1, 3.2, 3.3).asDiagonal();
  EXPECT_LE((c.inertia - expected).cwiseAbs().maxCoeff(), 1e-14);
  // Off an axis: 2 kg at (0, 1, 1) and 2 kg at (0, -1, -1): CoM at 0, I = 2 * 2 * (2 * 1 - r r')
  // per mass: I_xx = 8, I_yy = I_zz = 4, I_yz = -4.
  RigidBodyInertia p, q;
  p.mass = q.mass = 2;
  p.com = Vector3d(0, 1, 1);
  q.com = -p.com;
  const RigidBodyInertia pq = Combine(p, q);
  Matrix3d by_hand;
  by_hand << 8, 0, 0, 0, 4, -4, 0, -4, 4;
  EXPECT_LE((pq.inertia - by_hand).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE(pq.com.norm(), 1e-15);
  // A massless body changes nothing.
  const RigidBodyInertia same = Combine(PaperLink(), RigidBodyInertia{});
  ExpectSameBody(same, PaperLink(), 1e-15);
}

class InertiaPayload : public MujocoTest {};

TEST_F(InertiaPayload, AddsToTheTipBodyInTheSiteFrame) {
  ModelPtr model = LoadModel(SourcePath("models/planar3_mounted.xml"));
  mjModel* m = model.get();
  const ArmIndex arm = IndexArm(m);
  const int link3 = m->site_bodyid[arm.ee_site];
  ASSERT_EQ(link3, mj_name2id(m, mjOBJ_BODY, "link3"));
  PayloadSettings payload;
  payload.mass_kg = 2;
  payload.com_m = {0.1, 0, 0};
  payload.inertia_kgm2 = {0.01, 0.02, 0.03};
  AttachPayload(m, arm, payload, 0.5);
  // Half the payload, 1 kg at x = 1.1 (the ee site at x = 1), with the link's 1 kg at 0.5: the
  // CoM at 0.8; reduced mass 0.5 times 0.6^2 = 0.18 on y and z, plus half the payload's moments.
  const RigidBodyInertia b = BodyInertia(m, link3);
  EXPECT_NEAR(b.mass, 2, 1e-15);
  EXPECT_LE((b.com - Vector3d(0.8, 0, 0)).norm(), 1e-15);
  Matrix3d expected = Vector3d(0.001 + 0.005, 0.75 + 0.01 + 0.18, 0.75 + 0.015 + 0.18).asDiagonal();
  EXPECT_LE((b.inertia - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(m->body_subtreemass[arm.link1_body], 4, 1e-14);  // SetModelConstants ran
}

TEST_F(InertiaPayload, FollowsATurnedSite) {
  ModelPtr model = LoadModel(SourcePath("models/planar3_mounted.xml"));
  mjModel* m = model.get();
  const ArmIndex arm = IndexArm(m);
  const int link3 = m->site_bodyid[arm.ee_site];
  // Turn the site by 90 degrees about z: its x axis is the body's y axis.
  mjtNum* q = m->site_quat + 4 * arm.ee_site;
  q[0] = std::sqrt(0.5);
  q[1] = q[2] = 0;
  q[3] = std::sqrt(0.5);
  PayloadSettings payload;
  payload.mass_kg = 1;
  payload.com_m = {0.2, 0, 0};
  payload.inertia_kgm2 = {0.04, 0, 0};  // a point mass plus a moment about the site's x
  AttachPayload(m, arm, payload, 1);
  const RigidBodyInertia b = BodyInertia(m, link3);
  EXPECT_NEAR(b.mass, 2, 1e-15);
  // The payload at body (1, 0.2, 0): CoM ((0.5 + 1) / 2, 0.1, 0).
  EXPECT_LE((b.com - Vector3d(0.75, 0.1, 0)).norm(), 1e-15);
  // Parallel axis: the two 1 kg CoMs are r = +-(0.25, 0.1, 0) from the joint CoM;
  // sum m (|r|^2 1 - r r') = 2 * [[0.01, -0.025, 0], [-0.025, 0.0625, 0], [0, 0, 0.0725]],
  // and the payload's 0.04 about the site's x, i.e. the body's y.
  Matrix3d expected;
  expected << 0.001 + 0.02, -0.05, 0, -0.05, 0.75 + 0.125 + 0.04, 0, 0, 0, 0.75 + 0.145;
  EXPECT_LE((b.inertia - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NE(m->body_iquat[4 * link3], 1.0);  // principal axes no longer the body's
}

TEST_F(InertiaPayload, NothingWithoutAPayload) {
  ModelPtr model = LoadModel(SourcePath("models/planar3_mounted.xml"));
  ModelPtr truth = CopyModel(model.get());
  const ArmIndex arm = IndexArm(model.get());
  PayloadSettings payload;
  AttachPayload(model.get(), arm, payload, 1);  // mass 0
  payload.mass_kg = 2;
  AttachPayload(model.get(), arm, payload, 0);  // unknown to the nominal model
  EXPECT_TRUE(SameBodies(model.get(), truth.get()));
  payload.com_m = {0, 0};
  EXPECT_THROW(AttachPayload(model.get(), arm, payload, 1), InputError);
}

}  // namespace
}  // namespace basereact
