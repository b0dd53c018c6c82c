// Sensors and valves for realism (realism/realism.h), applied in C++ once per control tick with a
// seeded generator per run (MuJoCo's own sensor noise is not used: 2.2.2 stores it but does not
// apply it). Each class is a pure function of its inputs and its own random streams.
#ifndef BASEREACT_REALISM_SENSORS_H_
#define BASEREACT_REALISM_SENSORS_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <vector>

#include "model/arm.h"
#include "model/reaction.h"
#include "realism/random.h"
#include "realism/realism.h"

namespace basereact {

// A sampled channel: first-order low-pass (the sensor's own; exact discretization of
// 1 / (1 + s / (2 pi f_c)) for a signal held over each tick, starting at the first sample), then
// + bias, + white noise, quantization to the nearest multiple of `resolution`, and a delay of
// whole ticks (the first `delay` outputs repeat the first processed sample).
struct ChannelSpec {
  double cutoff_hz = 0;   // 0 = no filter
  double bias = 0;        // a constant
  double noise = 0;       // sigma
  double resolution = 0;  // 0 = none
  int delay = 0;          // ticks (>= 0)
};

// Per channel c and tick k (x the truth, y the filter's state):
//   y_0 = x_0,  y_k = y_{k-1} + alpha_c (x_k - y_{k-1}),  alpha_c = 1 - exp(-2 pi f_c dt)
//   (y_k = x_k exactly without a filter),
//   v_k = round((y_k + bias_c + noise_c N_k) / res_c) res_c   (no rounding when res_c = 0),
//   output_k = v_{max(0, k - delay_c)}.
// Random draws: one N(0, 1) per tick for each channel with noise > 0, in channel order; channels
// with noise 0 consume nothing (an ideal chain draws nothing; turning one channel's noise on
// shifts the draws of the noisy channels after it). With every spec at its default the output is
// the input, bit for bit.
class SignalChain {
 public:
  // One spec per channel; `dt` is the sampling period (s). Noise from the stream `rng`.
  SignalChain(std::vector<ChannelSpec> channels, double dt, Rng rng);
  // The sensed values (channels) for the true values at this tick (truth.size() must equal the
  // number of channels: std::invalid_argument otherwise).
  Eigen::VectorXd Sample(const Eigen::VectorXd& truth);

  int channels() const { return static_cast<int>(channels_.size()); }

 private:
  std::vector<ChannelSpec> channels_;
  std::vector<double> alpha_;  // low-pass: y += alpha (x - y); 1 = no filter
  Eigen::VectorXd filtered_;
  bool started_ = false;
  std::vector<std::deque<double>> pipeline_;  // per channel: processed samples not yet output
  Rng rng_;
};

// The mount's six-axis force/torque sensor, channels (fx fy fz mx my mz) in the frame of the
// wrench it is given: biases bias_n (forces) and bias_nm (moments) times N(0, 1), six draws in
// channel order from stream "ft/bias" of `seed` in the constructor (always six, so an axis's bias
// does not depend on the other sigmas); noise from stream "ft/noise". `dt`: the tick (s).
class ForceTorqueSensor {
 public:
  ForceTorqueSensor(const ForceTorqueSensorSettings& s, double dt, std::uint64_t seed);
  Wrench Sample(const Wrench& truth);
  // The per-run biases drawn (fx fy fz mx my mz; N, N m).
  const Eigen::Matrix<double, 6, 1>& bias() const { return bias_; }

 private:
  Eigen::Matrix<double, 6, 1> bias_;  // before chain_: the chain is built from it
  SignalChain chain_;
};

// Joint encoders and rates (every hinge and slide of the model) and the floating base's
// navigation solution (free joint: position, attitude as a small rotation about a random axis,
// linear and angular velocity). Streams "encoder" and "nav" of `seed`. Other joint types (ball)
// are passed through exactly.
//
// Per joint, in joint order (every value is the true one when its sigma and step are 0):
//  - hinge: angle = Q(q + noise_rad N, resolution_rad), rate = Q(v + rate_noise_rad_s N,
//    rate_resolution_rad_s), Q(x, r) = round(x / r) r (identity for r = 0). Noise is added before
//    the quantization: the encoder digitizes a reading that already carries the (analog or
//    mounting) error, so the output is always a multiple of the step;
//  - slide: position = Q(q + noise_m N, resolution_m), rate = v + rate_noise_m_s N;
//  - free: position + position_noise_m N3 (world), attitude q (x) exp(attitude_noise_rad N3)
//    (a rotation vector with N(0, sigma^2) components in the body frame, so the angle to the truth
//    has RMS sigma sqrt(3); the result is a unit quaternion), linear velocity (world frame) +
//    velocity_noise_m_s N3, angular velocity (body frame, MuJoCo 2.2.2's free-joint qvel) +
//    rate_noise_rad_s N3;
//  - ball: exact.
// Draws only for sigmas > 0: from "encoder" per hinge/slide its position then its rate; from
// "nav" per free joint position (3), attitude (3), velocity (3), rate (3).
class StateSensor {
 public:
  StateSensor(const mjModel* m, const EncoderSettings& encoder, const NavigationSettings& nav,
              std::uint64_t seed);
  // The sensed qpos (nq) and qvel (nv) of the true state in `d` (resized as needed).
  void Sense(const mjData* d, Eigen::VectorXd* qpos, Eigen::VectorXd* qvel);

 private:
  void SenseEncoder(int joint, Eigen::VectorXd* qpos, Eigen::VectorXd* qvel);
  void SenseNavigation(int joint, Eigen::VectorXd* qpos, Eigen::VectorXd* qvel);

  const mjModel* m_;
  EncoderSettings encoder_;
  NavigationSettings nav_;
  Rng encoder_rng_, nav_rng_;
};

// On/off thruster valves: every 1/valve_hz the valve of each channel opens for a whole number of
// minimum impulse bits (each min_impulse_ns / full thrust long, rounded to whole ticks), at full
// thrust in the demanded direction; the impulse not delivered is carried to the next period
// (sigma-delta). Between valve commands the channel's thrust is full or zero, tick by tick.
//
// period_ticks = max(1, round(1 / (valve_hz dt))), per channel bit_ticks_c = max(1,
// round(min_impulse_ns / (full_c dt))) and BitImpulse(c) = full_c bit_ticks_c dt. At the first
// tick of each period, per channel: owed += demand period_ticks dt (the demand at the period's
// start, held over the period), n = min(floor(|owed| / bit), floor(period_ticks / bit_ticks))
// bits fire from this tick on at sign(owed) full, owed -= sign(owed) n bit. A saturated channel
// (n capped) carries at most one bit of the excess (no wind-up: the thrust follows the demand
// again as soon as it is within reach). A bit longer than the period (bit_ticks > period_ticks)
// fires one bit at a time, the periods that start while it is still firing only accumulating.
// With min_impulse_ns = 0 the thrust is the demand (continuous). ThrusterSettings::full_thrust is
// not read here: the caller resolves it (or the MJCF ctrlrange) into `full`.
class ThrusterValves {
 public:
  // `full` (one per channel, > 0): thrust when open (N or N m); `dt` the control tick (s).
  // std::invalid_argument for full <= 0 or valve_hz <= 0 with min_impulse_ns > 0.
  ThrusterValves(const ThrusterSettings& s, std::vector<double> full, double dt);
  // The thrusts for this tick from the demanded (continuous) thrusts, one per channel.
  Eigen::VectorXd Apply(const Eigen::VectorXd& demand);
  // Impulse of one bit as delivered, per channel (full thrust x whole ticks; N s or N m s).
  double BitImpulse(int channel) const;

  bool continuous() const { return continuous_; }
  int period_ticks() const { return period_ticks_; }
  int bit_ticks(int channel) const { return bit_ticks_[channel]; }

 private:
  std::vector<double> full_;
  double dt_;
  bool continuous_ = true;
  int period_ticks_ = 1;
  std::vector<int> bit_ticks_;
  long tick_ = 0;
  std::vector<double> owed_;  // impulse demanded and not yet delivered
  std::vector<int> on_ticks_left_;
  std::vector<int> sign_;
};

}  // namespace basereact

#endif  // BASEREACT_REALISM_SENSORS_H_
