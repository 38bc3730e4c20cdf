#include "sim/glove/sim_glove.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "common/error.h"

namespace apprentice::sim {

SimGlove::SimGlove(const hal::Clock& clock, uint64_t seed, double noise_m) : clock_(clock), rng_(seed) {
  setNoise(noise_m);
  start_us_ = clock_.micros();
}

void SimGlove::setNoise(double noise_m) {
  if (!std::isfinite(noise_m) || noise_m < 0)
    throw Error("glove: noise_m must be >= 0 (got " + std::to_string(noise_m) + ")");
  noise_m_ = noise_m;
  tracker_.reset();
  tracker_state_.clear();
}

void SimGlove::reseed(uint64_t seed) {
  rng_.seed(seed);
  noise_.reset();
  if (tracker_) setTrackerNoise(*tracker_);  // its slow errors restart from the new stream
}

void SimGlove::setTrackerNoise(const GloveNoise& n) {
  for (double v : {n.common_sigma_m, n.sensor_sigma_m, n.position_jitter_m, n.orientation_sigma_rad})
    if (!std::isfinite(v) || v < 0) throw Error("glove: tracker noise parameters must be finite and >= 0");
  if (!std::isfinite(n.correlation_time_s) || n.correlation_time_s <= 0)
    throw Error("glove: tracker noise correlation time must be > 0");
  const double dt = 1.0 / hal::kGloveRateHz;
  std::vector<GaussMarkov3> state;
  state.emplace_back(n.common_sigma_m, dt, n.correlation_time_s, rng_);
  for (int s = 0; s < hal::kGloveSensors; ++s) state.emplace_back(n.sensor_sigma_m, dt, n.correlation_time_s, rng_);
  state.emplace_back(n.orientation_sigma_rad, dt, n.correlation_time_s, rng_);
  tracker_state_ = std::move(state);
  tracker_ = n;
  noise_m_ = 0.0;
}

void SimGlove::load(std::unique_ptr<HandMotionSource> source) {
  source_ = std::move(source);
  start_us_ = clock_.micros();
  last_read_us_ = start_us_;
  next_sample_ = 0;
}

void SimGlove::addTrackerError(hal::GloveReading& r) {
  // One step of the slow errors per sample taken (samples are 1/30 s apart).
  const Eigen::Vector3d common = tracker_state_[0].step(rng_);
  std::normal_distribution<double> jitter(0.0, tracker_->position_jitter_m);
  for (int s = 0; s < hal::kGloveSensors; ++s) {
    const Eigen::Vector3d e = common + tracker_state_[size_t(1 + s)].step(rng_) +
                              Eigen::Vector3d(jitter(rng_), jitter(rng_), jitter(rng_));
    for (int a = 0; a < 3; ++a) r.sensor[s].position_m[a] += e(a);
  }
  // The back-of-hand sensor's orientation error (the fingertip sensors' orientation is unused).
  const Eigen::Vector3d w = tracker_state_.back().step(rng_);
  if (w.norm() > 0) {
    double* q = r.sensor[0].quaternion;
    Eigen::Quaterniond meas = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())) *
                              Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    meas.normalize();
    q[0] = meas.w();
    q[1] = meas.x();
    q[2] = meas.y();
    q[3] = meas.z();
  }
}

hal::Status SimGlove::read(hal::GloveReading& out) {
  const uint64_t now = clock_.micros();
  if (now < start_us_ || now < last_read_us_) {  // the clock went back: start over
    start_us_ = now;
    next_sample_ = 0;
  }
  last_read_us_ = now;
  // Sample k is taken at start + k / 30 s.
  const uint64_t k = static_cast<uint64_t>((now - start_us_) * hal::kGloveRateHz / 1e6);
  if (k < next_sample_) return hal::Status::kNoData;
  next_sample_ = k + 1;
  const uint64_t t_us = start_us_ + static_cast<uint64_t>(std::llround(k * 1e6 / hal::kGloveRateHz));
  const double t_s = static_cast<double>(t_us - start_us_) * 1e-6;
  hal::SensorPose truth[hal::kGloveSensors];
  HandMotionSource& src = source_ ? *source_ : builtin_;
  if (src.poseAt(t_s, truth)) std::copy(truth, truth + hal::kGloveSensors, last_);
  out.time_us = t_us;
  for (int s = 0; s < hal::kGloveSensors; ++s) out.sensor[s] = last_[s];
  if (tracker_) addTrackerError(out);
  else
    for (auto& sensor : out.sensor)
      for (double& p : sensor.position_m) p += noise_m_ * noise_(rng_);
  return hal::Status::kOk;
}

}  // namespace apprentice::sim
