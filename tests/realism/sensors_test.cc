#include "realism/sensors.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "model/model.h"
#include "realism/random.h"
#include "realism/realism.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

constexpr double kDt = 1e-3;  // the control tick of every model (s)

// Mean and sample standard deviation.
struct Moments {
  double mean = 0, std = 0;
};
Moments MomentsOf(const std::vector<double>& x) {
  double sum = 0, sum2 = 0;
  for (double v : x) sum += v;
  const double mean = sum / x.size();
  for (double v : x) sum2 += (v - mean) * (v - mean);
  return {mean, std::sqrt(sum2 / (x.size() - 1))};
}

Eigen::VectorXd RandomVector(Rng* rng, int n, double scale) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = scale * rng->Normal();
  return v;
}

// Whether x is an integer multiple of `step` (up to the rounding of x / step).
bool IsMultiple(double x, double step) {
  const double k = x / step;
  return std::abs(k - std::round(k)) <= 1e-9 * std::max(1.0, std::abs(k));
}

// ---- SignalChain ------------------------------------------------------------------------------

TEST(SensorsSignalChain, NoiseHasTheStatedSigmaAndZeroMean) {
  constexpr int kN = 20000;
  const double sigma = 0.3, x = 2.5;
  ChannelSpec spec;
  spec.noise = sigma;
  SignalChain chain({ChannelSpec{}, spec}, kDt, Rng(7, "test/noise"));
  std::vector<double> samples;
  for (int k = 0; k < kN; ++k) {
    const Eigen::VectorXd y = chain.Sample(Eigen::Vector2d(-1.0, x));
    ASSERT_EQ(y[0], -1.0);  // the ideal channel beside it is untouched
    samples.push_back(y[1]);
  }
  const Moments m = MomentsOf(samples);
  // The std of a sample std is sigma / sqrt(2 N) = 0.5% of sigma: 3% is 6 of its sigmas.
  EXPECT_NEAR(m.std, sigma, 0.03 * sigma);
  // The sample mean's std is sigma / sqrt(N): 5 of them.
  EXPECT_NEAR(m.mean, x, 5 * sigma / std::sqrt(kN));
}

TEST(SensorsSignalChain, IdealChainIsTheIdentityBitForBit) {
  Rng inputs(1, "test/inputs");
  SignalChain chain(std::vector<ChannelSpec>(4), kDt, Rng(1, "test/chain"));
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd x = RandomVector(&inputs, 4, std::pow(10.0, k % 7 - 3));
    const Eigen::VectorXd y = chain.Sample(x);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(y[i], x[i]) << "tick " << k << " channel " << i;
  }
}

TEST(SensorsSignalChain, DelayOutputsTheInputOfKTicksBefore) {
  for (int delay : {0, 1, 5}) {
    ChannelSpec spec;
    spec.delay = delay;
    SignalChain chain({spec}, kDt, Rng(3, "test/chain"));
    Rng inputs(delay, "test/inputs");
    std::vector<double> x;
    for (int t = 0; t < 50; ++t) {
      x.push_back(inputs.Normal());
      const double y = chain.Sample(Eigen::VectorXd::Constant(1, x.back()))[0];
      // Before `delay` ticks have passed: the first input.
      ASSERT_EQ(y, x[std::max(0, t - delay)]) << "delay " << delay << " tick " << t;
    }
  }
}

TEST(SensorsSignalChain, QuantizedOutputsAreMultiplesWithinHalfAStep) {
  const double res = 0.0625, res2 = 1e-3;
  ChannelSpec a, b;
  a.resolution = res;
  b.resolution = res2;
  SignalChain chain({a, b}, kDt, Rng(3, "test/chain"));
  Rng inputs(5, "test/inputs");
  int moved = 0;
  for (int t = 0; t < 2000; ++t) {
    const Eigen::VectorXd x = RandomVector(&inputs, 2, 3.0);
    const Eigen::VectorXd y = chain.Sample(x);
    ASSERT_TRUE(IsMultiple(y[0], res)) << y[0];
    ASSERT_TRUE(IsMultiple(y[1], res2)) << y[1];
    ASSERT_LE(std::abs(y[0] - x[0]), res / 2 * (1 + 1e-12));
    ASSERT_LE(std::abs(y[1] - x[1]), res2 / 2 * (1 + 1e-12));
    if (y[0] != x[0]) ++moved;
  }
  EXPECT_GT(moved, 1900);  // the quantization does act (random inputs are almost never on the grid)
}

TEST(SensorsSignalChain, LowPassStepResponseReaches63PercentAtTau) {
  const double tau = 0.02;  // s: 20 ticks
  ChannelSpec spec;
  spec.cutoff_hz = 1 / (2 * M_PI * tau);
  SignalChain chain({spec}, kDt, Rng(3, "test/chain"));
  EXPECT_EQ(chain.Sample(Eigen::VectorXd::Zero(1))[0], 0.0);  // y_0 = x_0: starts settled
  double y = 0;
  for (int k = 1; k <= 20; ++k) {
    y = chain.Sample(Eigen::VectorXd::Ones(1))[0];  // the unit step from tick 1 on
    if (k == 1) {
      EXPECT_GT(y, 0.0);
    }
  }
  // At t = tau after the step: 1 - 1/e (exact up to rounding for the held input; 1% asked).
  EXPECT_NEAR(y, 1 - std::exp(-1.0), 0.01 * (1 - std::exp(-1.0)));
  for (int k = 0; k < 500; ++k) y = chain.Sample(Eigen::VectorXd::Ones(1))[0];
  EXPECT_NEAR(y, 1.0, 1e-9);  // unit DC gain
}

TEST(SensorsSignalChain, DrawsOnlyForNoisyChannels) {
  ChannelSpec noisy;
  noisy.noise = 1;
  // An ideal channel before the noisy one consumes nothing: the noisy channel's sequence is the
  // stream's own Normal() sequence.
  SignalChain chain({ChannelSpec{}, noisy}, kDt, Rng(9, "s"));
  Rng reference(9, "s");
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(chain.Sample(Eigen::Vector2d::Zero())[1], reference.Normal());
  }
}

TEST(SensorsSignalChain, SameSeedSameSequenceOtherSeedOrStreamIndependent) {
  ChannelSpec spec;
  spec.noise = 1;
  auto sequence = [&](std::uint64_t seed, const char* stream) {
    SignalChain chain({spec}, kDt, Rng(seed, stream));
    std::vector<double> out;
    for (int k = 0; k < 20000; ++k) out.push_back(chain.Sample(Eigen::VectorXd::Zero(1))[0]);
    return out;
  };
  const std::vector<double> a = sequence(11, "ft/noise");
  EXPECT_EQ(a, sequence(11, "ft/noise"));
  // Independent: the correlation of two unit-variance sequences has std 1/sqrt(N) = 0.007;
  // 0.05 is 7 of them (and no sample coincides).
  for (const std::vector<double>& b : {sequence(12, "ft/noise"), sequence(11, "encoder")}) {
    double dot = 0;
    int equal = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      dot += a[k] * b[k];
      equal += a[k] == b[k];
    }
    EXPECT_LT(std::abs(dot / a.size()), 0.05);
    EXPECT_EQ(equal, 0);
  }
}

TEST(SensorsSignalChain, RejectsAWrongNumberOfValues) {
  SignalChain chain(std::vector<ChannelSpec>(2), kDt, Rng(1, "s"));
  EXPECT_THROW(chain.Sample(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

// ---- ForceTorqueSensor ------------------------------------------------------------------------

Wrench RandomWrench(Rng* rng) {
  Wrench w;
  w.force = RandomVector(rng, 3, 5.0);
  w.moment = RandomVector(rng, 3, 2.0);
  return w;
}

TEST(SensorsForceTorque, IdealSensorIsTheIdentityBitForBit) {
  ForceTorqueSensor sensor(RealismPreset("ideal").ft, kDt, 42);
  Rng inputs(2, "test/inputs");
  for (int k = 0; k < 1000; ++k) {
    const Wrench w = RandomWrench(&inputs);
    const Wrench s = sensor.Sample(w);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(s.force[i], w.force[i]);
      ASSERT_EQ(s.moment[i], w.moment[i]);
    }
  }
}

TEST(SensorsForceTorque, BiasIsConstantAndDependsOnTheSeed) {
  ForceTorqueSensorSettings s;
  s.bias_n = 0.2;
  s.bias_nm = 0.01;
  ForceTorqueSensor sensor(s, kDt, 1), other(s, kDt, 2);
  Rng inputs(2, "test/inputs");
  Eigen::Matrix<double, 6, 1> first;
  for (int k = 0; k < 200; ++k) {
    const Wrench w = RandomWrench(&inputs);
    const Wrench y = sensor.Sample(w);
    Eigen::Matrix<double, 6, 1> offset;
    offset << y.force - w.force, y.moment - w.moment;
    if (k == 0) first = offset;
    // The same offset every tick (up to the rounding of the addition).
    ASSERT_LT((offset - first).cwiseAbs().maxCoeff(), 1e-14) << "tick " << k;
  }
  EXPECT_LT((first - sensor.bias()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_GT(first.head<3>().cwiseAbs().minCoeff(), 0.0);  // every axis biased
  EXPECT_GT(first.tail<3>().cwiseAbs().minCoeff(), 0.0);
  EXPECT_LT(first.tail<3>().cwiseAbs().maxCoeff(), 10 * s.bias_nm);       // the moments' sigma
  EXPECT_TRUE((sensor.bias() - other.bias()).cwiseAbs().minCoeff() > 0);  // another seed
  // Same seed: same biases; the bias stream does not depend on the noise settings.
  s.noise_n = 1;
  EXPECT_EQ(ForceTorqueSensor(s, kDt, 1).bias(), sensor.bias());
}

TEST(SensorsForceTorque, FlightPresetQuantizesAndDelays) {
  const ForceTorqueSensorSettings s = RealismPreset("flight").ft;
  ForceTorqueSensor sensor(s, kDt, 5);
  Wrench w;
  w.force = Eigen::Vector3d(3, -2, 1);
  w.moment = Eigen::Vector3d(0.5, 0.1, -0.3);
  for (int k = 0; k < 100; ++k) {
    const Wrench y = sensor.Sample(w);
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(IsMultiple(y.force[i], s.resolution_n));
      ASSERT_TRUE(IsMultiple(y.moment[i], s.resolution_nm));
      // Bias (a few sigma at most) + noise (6 sigma) + half a step.
      ASSERT_NEAR(y.force[i], w.force[i], 5 * s.bias_n + 6 * s.noise_n + s.resolution_n);
    }
  }
}

// ---- StateSensor ------------------------------------------------------------------------------

class SensorsState : public MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = LoadModel(SourcePath("models/planar3_floating.xml"));
    data_ = MakeData(model_.get());
    ASSERT_EQ(model_->jnt_type[0], mjJNT_FREE);
    const double qpos[] = {1.1, 0.9, -0.05, 0.8, 0.1, -0.2, 0.3, 0.41234, -1.30071, 2.20049};
    const double qvel[] = {0.01, -0.02, 0.03, 0.1, -0.2, 0.3, 0.7, -0.4, 1.5};
    ASSERT_EQ(model_->nq, 10);
    ASSERT_EQ(model_->nv, 9);
    mju_copy(data_->qpos, qpos, 10);
    mju_normalize4(data_->qpos + 3);
    mju_copy(data_->qvel, qvel, 9);
    mj_forward(model_.get(), data_.get());
  }
  Eigen::Map<const Eigen::VectorXd> TrueQpos() const { return {data_->qpos, model_->nq}; }
  Eigen::Map<const Eigen::VectorXd> TrueQvel() const { return {data_->qvel, model_->nv}; }

  ModelPtr model_;
  DataPtr data_;
};

TEST_F(SensorsState, IdealSettingsCopyTheStateExactly) {
  const RealismSettings ideal = RealismPreset("ideal");
  StateSensor sensor(model_.get(), ideal.encoder, ideal.nav, 3);
  Eigen::VectorXd qpos, qvel;
  for (int k = 0; k < 3; ++k) {
    sensor.Sense(data_.get(), &qpos, &qvel);
    ASSERT_EQ(qpos.size(), 10);
    ASSERT_EQ(qvel.size(), 9);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(qpos[i], data_->qpos[i]) << i;
    for (int i = 0; i < 9; ++i) EXPECT_EQ(qvel[i], data_->qvel[i]) << i;
  }
}

TEST_F(SensorsState, EncoderResolutionGivesMultiplesAndLeavesTheBaseAlone) {
  EncoderSettings e;
  e.resolution_rad = 1e-3;
  e.rate_resolution_rad_s = 0.01;
  e.noise_rad = 2e-4;  // noise before the quantization: still multiples
  StateSensor sensor(model_.get(), e, NavigationSettings{}, 3);
  Eigen::VectorXd qpos, qvel;
  sensor.Sense(data_.get(), &qpos, &qvel);
  for (int j = 1; j < 4; ++j) {  // the hinges j1..j3
    const int a = model_->jnt_qposadr[j], v = model_->jnt_dofadr[j];
    EXPECT_TRUE(IsMultiple(qpos[a], e.resolution_rad)) << qpos[a];
    EXPECT_TRUE(IsMultiple(qvel[v], e.rate_resolution_rad_s)) << qvel[v];
    EXPECT_NEAR(qpos[a], data_->qpos[a], e.resolution_rad / 2 + 6 * e.noise_rad);
    EXPECT_LE(std::abs(qvel[v] - data_->qvel[v]), e.rate_resolution_rad_s / 2 * (1 + 1e-12));
    EXPECT_NE(qpos[a], data_->qpos[a]);
  }
  for (int i = 0; i < 7; ++i) EXPECT_EQ(qpos[i], data_->qpos[i]) << i;  // the free joint
  for (int i = 0; i < 6; ++i) EXPECT_EQ(qvel[i], data_->qvel[i]) << i;
}

TEST_F(SensorsState, EncoderNoiseHasTheStatedSigma) {
  constexpr int kN = 20000;
  EncoderSettings e;
  e.noise_rad = 1e-3;
  e.rate_noise_rad_s = 0.02;
  StateSensor sensor(model_.get(), e, NavigationSettings{}, 8);
  Eigen::VectorXd qpos, qvel;
  std::vector<double> angle, rate;
  for (int k = 0; k < kN; ++k) {
    sensor.Sense(data_.get(), &qpos, &qvel);
    angle.push_back(qpos[8] - data_->qpos[8]);
    rate.push_back(qvel[7] - data_->qvel[7]);
  }
  // As for the chain: the sample std within 3% (6 of its sigmas), the mean within 5 sigma/sqrt(N).
  const Moments a = MomentsOf(angle), r = MomentsOf(rate);
  EXPECT_NEAR(a.std, e.noise_rad, 0.03 * e.noise_rad);
  EXPECT_NEAR(a.mean, 0, 5 * e.noise_rad / std::sqrt(kN));
  EXPECT_NEAR(r.std, e.rate_noise_rad_s, 0.03 * e.rate_noise_rad_s);
  EXPECT_NEAR(r.mean, 0, 5 * e.rate_noise_rad_s / std::sqrt(kN));
}

TEST_F(SensorsState, NavigationAttitudeNoiseIsAUnitQuaternionWithChiDistributedAngle) {
  constexpr int kN = 20000;
  NavigationSettings n;
  n.attitude_noise_rad = 0.01;
  StateSensor sensor(model_.get(), EncoderSettings{}, n, 4);
  Eigen::VectorXd qpos, qvel;
  double sum2 = 0;
  for (int k = 0; k < kN; ++k) {
    sensor.Sense(data_.get(), &qpos, &qvel);
    const mjtNum sensed[4] = {qpos[3], qpos[4], qpos[5], qpos[6]};
    ASSERT_NEAR(mju_norm(sensed, 4), 1.0, 1e-12);
    mjtNum inverse[4], relative[4];
    mju_negQuat(inverse, data_->qpos + 3);
    mju_mulQuat(relative, inverse, sensed);
    const double angle = 2 * std::atan2(mju_norm3(relative + 1), std::abs(relative[0]));
    sum2 += angle * angle;
    for (int i = 0; i < 3; ++i) ASSERT_EQ(qpos[i], data_->qpos[i]);  // position exact
    for (int i = 0; i < 9; ++i) ASSERT_EQ(qvel[i], data_->qvel[i]);
  }
  // The angle is sigma |N3|, chi with 3 dof: RMS sigma sqrt(3). The mean of sigma^2 chi^2_3
  // has relative std sqrt(6 / (9 N)) = 0.58%, its root 0.29%: 2% is 7 of them.
  const double rms = std::sqrt(sum2 / kN);
  EXPECT_NEAR(rms, n.attitude_noise_rad * std::sqrt(3.0),
              0.02 * n.attitude_noise_rad * std::sqrt(3.0));
}

TEST_F(SensorsState, NavigationNoiseOnPositionAndRatesAndStreamsIndependent) {
  constexpr int kN = 20000;
  NavigationSettings n;
  n.position_noise_m = 0.005;
  n.velocity_noise_m_s = 1e-3;
  n.rate_noise_rad_s = 2e-4;
  EncoderSettings e;
  e.noise_rad = 1e-3;
  StateSensor sensor(model_.get(), e, n, 6);
  StateSensor encoder_only(model_.get(), e, NavigationSettings{}, 6);
  Eigen::VectorXd qpos, qvel, qpos2, qvel2;
  std::vector<double> px, vy, wz;
  for (int k = 0; k < kN; ++k) {
    sensor.Sense(data_.get(), &qpos, &qvel);
    encoder_only.Sense(data_.get(), &qpos2, &qvel2);
    ASSERT_EQ(qpos.tail<3>(), qpos2.tail<3>());  // the encoders' draws ignore the nav noise
    px.push_back(qpos[0] - data_->qpos[0]);
    vy.push_back(qvel[1] - data_->qvel[1]);
    wz.push_back(qvel[5] - data_->qvel[5]);
  }
  // Sample std within 3% (6 of its sigmas, as above).
  EXPECT_NEAR(MomentsOf(px).std, n.position_noise_m, 0.03 * n.position_noise_m);
  EXPECT_NEAR(MomentsOf(vy).std, n.velocity_noise_m_s, 0.03 * n.velocity_noise_m_s);
  EXPECT_NEAR(MomentsOf(wz).std, n.rate_noise_rad_s, 0.03 * n.rate_noise_rad_s);
}

TEST_F(SensorsState, SameSeedSameReadingsOtherSeedOther) {
  EncoderSettings e;
  e.noise_rad = 1e-3;
  NavigationSettings n;
  n.attitude_noise_rad = 1e-3;
  StateSensor a(model_.get(), e, n, 1), b(model_.get(), e, n, 1), c(model_.get(), e, n, 2);
  Eigen::VectorXd qa, va, qb, vb, qc, vc;
  for (int k = 0; k < 10; ++k) {
    a.Sense(data_.get(), &qa, &va);
    b.Sense(data_.get(), &qb, &vb);
    c.Sense(data_.get(), &qc, &vc);
    ASSERT_EQ(qa, qb);
    ASSERT_NE(qa[7], qc[7]);
    ASSERT_NE(qa[3], qc[3]);
  }
}

// ---- ThrusterValves ---------------------------------------------------------------------------

// Valves at 50 Hz (20 ticks) with a 3 mN s bit: 3 ticks at 1 N, 6 ticks at 0.5 N.
ThrusterSettings ValveSettings() {
  ThrusterSettings s;
  s.min_impulse_ns = 0.003;
  s.valve_hz = 50;
  return s;
}

TEST(SensorsThrusterValves, GeometryOfPeriodsAndBits) {
  ThrusterValves valves(ValveSettings(), {1.0, 0.5}, kDt);
  EXPECT_FALSE(valves.continuous());
  EXPECT_EQ(valves.period_ticks(), 20);
  EXPECT_EQ(valves.bit_ticks(0), 3);
  EXPECT_EQ(valves.bit_ticks(1), 6);
  EXPECT_NEAR(valves.BitImpulse(0), 0.003, 1e-15);
  EXPECT_NEAR(valves.BitImpulse(1), 0.003, 1e-15);
  // A bit shorter than a tick is one tick long: the delivered bit is larger than asked.
  ThrusterSettings tiny = ValveSettings();
  tiny.min_impulse_ns = 1e-4;
  EXPECT_NEAR(ThrusterValves(tiny, {1.0}, kDt).BitImpulse(0), 1e-3, 1e-15);
}

TEST(SensorsThrusterValves, ConstantDemandIsDeliveredInWholeBitsOnAverage) {
  const std::vector<double> full = {1.0, 0.5, 2.0};
  ThrusterValves valves(ValveSettings(), full, kDt);
  const Eigen::Vector3d demand(0.37, -0.12, 0.011);
  constexpr int kPeriods = 500;
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int p = 0; p < kPeriods; ++p) {
    Eigen::Vector3d period = Eigen::Vector3d::Zero();
    for (int k = 0; k < valves.period_ticks(); ++k) {
      const Eigen::VectorXd thrust = valves.Apply(demand);
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(thrust[c] == 0 || std::abs(thrust[c]) == full[c]) << thrust[c];
        if (thrust[c] != 0) {
          ASSERT_EQ(thrust[c] > 0, demand[c] > 0);
        }
      }
      period += thrust * kDt;
    }
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(IsMultiple(period[c], valves.BitImpulse(c))) << "period " << p << " ch " << c;
    }
    total += period;
  }
  const double time = kPeriods * valves.period_ticks() * kDt;  // s, whole periods
  for (int c = 0; c < 3; ++c) {
    // Delivered = demanded - owed, |owed| < one bit (up to rounding: -0.12 N demands exactly
    // 400 bits, of which 399 are out and 0.9999... owed).
    EXPECT_LE(std::abs(total[c] / time - demand[c]), valves.BitImpulse(c) / time * (1 + 1e-9)) << c;
    EXPECT_GT(std::abs(total[c]), 0.0);
  }
}

TEST(SensorsThrusterValves, DemandBelowOneBitAccumulatesAndFiresLater) {
  ThrusterValves valves(ValveSettings(), {1.0}, kDt);
  // 0.04 N over a 20 ms period is 0.8 mN s: a bit (3 mN s) is owed in the fourth period.
  const Eigen::VectorXd demand = Eigen::VectorXd::Constant(1, 0.04);
  std::vector<double> impulse;
  for (int p = 0; p < 8; ++p) {
    double sum = 0;
    for (int k = 0; k < 20; ++k) sum += valves.Apply(demand)[0] * kDt;
    impulse.push_back(sum);
  }
  for (int p = 0; p < 3; ++p) EXPECT_EQ(impulse[p], 0.0) << p;
  EXPECT_NEAR(impulse[3], valves.BitImpulse(0), 1e-15);  // 3.2 mN s owed: one bit
  EXPECT_EQ(impulse[4], 0.0);                            // 0.2 + 0.8 = 1.0 owed
  EXPECT_EQ(impulse[5], 0.0);                            // 1.8
  EXPECT_EQ(impulse[6], 0.0);                            // 2.6
  EXPECT_NEAR(impulse[7], valves.BitImpulse(0), 1e-15);  // 3.4
}

TEST(SensorsThrusterValves, SaturatedDemandDoesNotWindUp) {
  ThrusterValves valves(ValveSettings(), {1.0}, kDt);
  for (int k = 0; k < 1000; ++k) {  // 10 N for 1 s, ten times the full thrust
    const double thrust = valves.Apply(Eigen::VectorXd::Constant(1, 10.0))[0];
    // 6 bits of 3 ticks fit in a period: 18 of its 20 ticks on.
    ASSERT_EQ(thrust, k % 20 < 18 ? 1.0 : 0.0) << k;
  }
  double after = 0;
  for (int k = 0; k < 1000; ++k) after += valves.Apply(Eigen::VectorXd::Zero(1))[0] * kDt;
  EXPECT_LE(after, valves.BitImpulse(0) + 1e-15);  // at most the one bit carried
}

TEST(SensorsThrusterValves, BitLongerThanThePeriodFiresOneBitAtATime) {
  ThrusterSettings s = ValveSettings();
  s.valve_hz = 500;  // 2 ticks per period, a bit of 3 ticks
  ThrusterValves valves(s, {1.0}, kDt);
  double total = 0;
  for (int k = 0; k < 10000; ++k) {
    const double thrust = valves.Apply(Eigen::VectorXd::Constant(1, -0.2))[0];
    ASSERT_TRUE(thrust == 0 || thrust == -1.0);
    total += thrust * kDt;
  }
  EXPECT_NEAR(total / 10.0, -0.2, 2 * valves.BitImpulse(0) / 10.0);
}

TEST(SensorsThrusterValves, ContinuousWithoutMinimumImpulse) {
  ThrusterValves valves(ThrusterSettings{}, {1.0, 2.0}, kDt);
  EXPECT_TRUE(valves.continuous());
  Rng inputs(3, "test/inputs");
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd demand = RandomVector(&inputs, 2, 3.0);
    const Eigen::VectorXd thrust = valves.Apply(demand);
    ASSERT_EQ(thrust, demand);
  }
}

TEST(SensorsThrusterValves, RejectsBadArguments) {
  EXPECT_THROW(ThrusterValves(ValveSettings(), {1.0, 0.0}, kDt), std::invalid_argument);
  ThrusterSettings no_rate = ValveSettings();
  no_rate.valve_hz = 0;
  EXPECT_THROW(ThrusterValves(no_rate, {1.0}, kDt), std::invalid_argument);
  ThrusterValves valves(ValveSettings(), {1.0}, kDt);
  EXPECT_THROW(valves.Apply(Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

}  // namespace
}  // namespace basereact
