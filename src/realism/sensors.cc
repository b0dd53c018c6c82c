#include "realism/sensors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace basereact {
namespace {

// round(x / step) step; x itself for step 0.
double Quantize(double x, double step) { return step > 0 ? std::round(x / step) * step : x; }

// x + sigma N(0, 1), drawing only for sigma > 0.
double AddNoise(double x, double sigma, Rng* rng) {
  return sigma > 0 ? x + sigma * rng->Normal() : x;
}

std::vector<ChannelSpec> ForceTorqueSpecs(const ForceTorqueSensorSettings& s,
                                          const Eigen::Matrix<double, 6, 1>& bias) {
  std::vector<ChannelSpec> specs(6);
  for (int c = 0; c < 6; ++c) {
    const bool force = c < 3;
    specs[c].cutoff_hz = s.cutoff_hz;
    specs[c].bias = bias[c];
    specs[c].noise = force ? s.noise_n : s.noise_nm;
    specs[c].resolution = force ? s.resolution_n : s.resolution_nm;
    specs[c].delay = s.delay_ticks;
  }
  return specs;
}

Eigen::Matrix<double, 6, 1> DrawForceTorqueBias(const ForceTorqueSensorSettings& s,
                                                std::uint64_t seed) {
  Rng rng(seed, "ft/bias");
  Eigen::Matrix<double, 6, 1> bias;
  for (int c = 0; c < 6; ++c) {
    const double n = rng.Normal();  // always drawn: each axis's bias depends on its sigma only
    const double sigma = c < 3 ? s.bias_n : s.bias_nm;
    bias[c] = sigma > 0 ? sigma * n : 0.0;
  }
  return bias;
}

}  // namespace

// ---- SignalChain ----------------------------------------------------------------------------

SignalChain::SignalChain(std::vector<ChannelSpec> channels, double dt, Rng rng)
    : channels_(std::move(channels)),
      alpha_(channels_.size(), 1.0),
      filtered_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(channels_.size()))),
      pipeline_(channels_.size()),
      rng_(std::move(rng)) {
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    const ChannelSpec& spec = channels_[c];
    if (spec.delay < 0) throw std::invalid_argument("SignalChain: negative delay");
    if (spec.cutoff_hz > 0) alpha_[c] = 1 - std::exp(-2 * M_PI * spec.cutoff_hz * dt);
  }
}

Eigen::VectorXd SignalChain::Sample(const Eigen::VectorXd& truth) {
  const std::size_t n = channels_.size();
  if (static_cast<std::size_t>(truth.size()) != n) {
    throw std::invalid_argument("SignalChain::Sample: " + std::to_string(truth.size()) +
                                " values for " + std::to_string(n) + " channels");
  }
  Eigen::VectorXd out(truth.size());
  for (std::size_t c = 0; c < n; ++c) {
    const ChannelSpec& spec = channels_[c];
    const Eigen::Index i = static_cast<Eigen::Index>(c);
    // Without a filter the state is the input itself (y + 1 (x - y) need not round to x).
    if (!started_ || spec.cutoff_hz <= 0) {
      filtered_[i] = truth[i];
    } else {
      filtered_[i] += alpha_[c] * (truth[i] - filtered_[i]);
    }
    double v = filtered_[i];
    if (spec.bias != 0) v += spec.bias;
    v = Quantize(AddNoise(v, spec.noise, &rng_), spec.resolution);
    std::deque<double>& queue = pipeline_[c];
    if (!started_) queue.assign(static_cast<std::size_t>(spec.delay), v);  // k < delay: tick 0's
    queue.push_back(v);
    out[i] = queue.front();
    queue.pop_front();
  }
  started_ = true;
  return out;
}

// ---- ForceTorqueSensor ----------------------------------------------------------------------

ForceTorqueSensor::ForceTorqueSensor(const ForceTorqueSensorSettings& s, double dt,
                                     std::uint64_t seed)
    : bias_(DrawForceTorqueBias(s, seed)),
      chain_(ForceTorqueSpecs(s, bias_), dt, Rng(seed, "ft/noise")) {}

Wrench ForceTorqueSensor::Sample(const Wrench& truth) {
  Eigen::VectorXd x(6);
  x << truth.force, truth.moment;
  const Eigen::VectorXd y = chain_.Sample(x);
  Wrench sensed;
  sensed.force = y.head<3>();
  sensed.moment = y.tail<3>();
  return sensed;
}

// ---- StateSensor ----------------------------------------------------------------------------

StateSensor::StateSensor(const mjModel* m, const EncoderSettings& encoder,
                         const NavigationSettings& nav, std::uint64_t seed)
    : m_(m), encoder_(encoder), nav_(nav), encoder_rng_(seed, "encoder"), nav_rng_(seed, "nav") {}

void StateSensor::Sense(const mjData* d, Eigen::VectorXd* qpos, Eigen::VectorXd* qvel) {
  *qpos = Eigen::Map<const Eigen::VectorXd>(d->qpos, m_->nq);
  *qvel = Eigen::Map<const Eigen::VectorXd>(d->qvel, m_->nv);
  for (int j = 0; j < m_->njnt; ++j) {
    switch (m_->jnt_type[j]) {
      case mjJNT_HINGE:
      case mjJNT_SLIDE:
        SenseEncoder(j, qpos, qvel);
        break;
      case mjJNT_FREE:
        SenseNavigation(j, qpos, qvel);
        break;
      default:  // ball: exact
        break;
    }
  }
}

void StateSensor::SenseEncoder(int joint, Eigen::VectorXd* qpos, Eigen::VectorXd* qvel) {
  const int a = m_->jnt_qposadr[joint], v = m_->jnt_dofadr[joint];
  const EncoderSettings& e = encoder_;
  if (m_->jnt_type[joint] == mjJNT_HINGE) {
    (*qpos)[a] = Quantize(AddNoise((*qpos)[a], e.noise_rad, &encoder_rng_), e.resolution_rad);
    (*qvel)[v] =
        Quantize(AddNoise((*qvel)[v], e.rate_noise_rad_s, &encoder_rng_), e.rate_resolution_rad_s);
  } else {
    (*qpos)[a] = Quantize(AddNoise((*qpos)[a], e.noise_m, &encoder_rng_), e.resolution_m);
    (*qvel)[v] = AddNoise((*qvel)[v], e.rate_noise_m_s, &encoder_rng_);
  }
}

void StateSensor::SenseNavigation(int joint, Eigen::VectorXd* qpos, Eigen::VectorXd* qvel) {
  const int a = m_->jnt_qposadr[joint], v = m_->jnt_dofadr[joint];
  const NavigationSettings& n = nav_;
  for (int k = 0; k < 3; ++k) {
    (*qpos)[a + k] = AddNoise((*qpos)[a + k], n.position_noise_m, &nav_rng_);
  }
  if (n.attitude_noise_rad > 0) {
    mjtNum rotation[3], quat[4];
    for (int k = 0; k < 3; ++k) rotation[k] = n.attitude_noise_rad * nav_rng_.Normal();
    for (int k = 0; k < 4; ++k) quat[k] = (*qpos)[a + 3 + k];
    // quat (x) exp(rotation): the rotation vector in the body frame (normalizes quat first).
    mju_quatIntegrate(quat, rotation, 1.0);
    mju_normalize4(quat);
    for (int k = 0; k < 4; ++k) (*qpos)[a + 3 + k] = quat[k];
  }
  for (int k = 0; k < 3; ++k) {
    (*qvel)[v + k] = AddNoise((*qvel)[v + k], n.velocity_noise_m_s, &nav_rng_);
  }
  for (int k = 3; k < 6; ++k) {
    (*qvel)[v + k] = AddNoise((*qvel)[v + k], n.rate_noise_rad_s, &nav_rng_);
  }
}

// ---- ThrusterValves -------------------------------------------------------------------------

ThrusterValves::ThrusterValves(const ThrusterSettings& s, std::vector<double> full, double dt)
    : full_(std::move(full)),
      dt_(dt),
      continuous_(!(s.min_impulse_ns > 0)),
      bit_ticks_(full_.size(), 1),
      owed_(full_.size(), 0.0),
      on_ticks_left_(full_.size(), 0),
      sign_(full_.size(), 0) {
  if (continuous_) return;
  if (!(s.valve_hz > 0)) throw std::invalid_argument("ThrusterValves: valve_hz must be > 0");
  if (!(dt > 0)) throw std::invalid_argument("ThrusterValves: dt must be > 0");
  period_ticks_ = std::max(1, static_cast<int>(std::lround(1 / (s.valve_hz * dt))));
  for (std::size_t c = 0; c < full_.size(); ++c) {
    if (!(full_[c] > 0)) {
      throw std::invalid_argument("ThrusterValves: full thrust of channel " + std::to_string(c) +
                                  " must be > 0");
    }
    bit_ticks_[c] = std::max(1, static_cast<int>(std::lround(s.min_impulse_ns / (full_[c] * dt))));
  }
}

double ThrusterValves::BitImpulse(int channel) const {
  return full_[channel] * bit_ticks_[channel] * dt_;
}

Eigen::VectorXd ThrusterValves::Apply(const Eigen::VectorXd& demand) {
  if (static_cast<std::size_t>(demand.size()) != full_.size()) {
    throw std::invalid_argument("ThrusterValves::Apply: " + std::to_string(demand.size()) +
                                " demands for " + std::to_string(full_.size()) + " channels");
  }
  if (continuous_) return demand;
  const bool period_start = tick_ % period_ticks_ == 0;
  Eigen::VectorXd thrust = Eigen::VectorXd::Zero(demand.size());
  for (std::size_t c = 0; c < full_.size(); ++c) {
    const Eigen::Index i = static_cast<Eigen::Index>(c);
    if (period_start) {
      owed_[c] += demand[i] * period_ticks_ * dt_;
      if (on_ticks_left_[c] == 0) {  // > 0 only for a bit longer than the period
        const double bit = BitImpulse(static_cast<int>(c));
        const double max_bits = std::max(1, period_ticks_ / bit_ticks_[c]);
        const double bits = std::min(std::floor(std::abs(owed_[c]) / bit), max_bits);
        sign_[c] = owed_[c] > 0 ? 1 : (owed_[c] < 0 ? -1 : 0);
        on_ticks_left_[c] = static_cast<int>(bits) * bit_ticks_[c];
        owed_[c] -= sign_[c] * bits * bit;
        owed_[c] = std::clamp(owed_[c], -bit, bit);  // saturated: no wind-up
      }
    }
    if (on_ticks_left_[c] > 0) {
      --on_ticks_left_[c];
      thrust[i] = sign_[c] * full_[c];
    }
  }
  ++tick_;
  return thrust;
}

}  // namespace basereact
