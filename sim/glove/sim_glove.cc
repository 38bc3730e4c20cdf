#include "sim/glove/sim_glove.h"

#include <algorithm>
#include <cmath>
#include <string>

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
}

void SimGlove::load(std::unique_ptr<HandMotionSource> source) {
  source_ = std::move(source);
  start_us_ = clock_.micros();
  last_read_us_ = start_us_;
  next_sample_ = 0;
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
  for (int s = 0; s < hal::kGloveSensors; ++s) {
    out.sensor[s] = last_[s];
    for (double& p : out.sensor[s].position_m) p += noise_m_ * noise_(rng_);
  }
  return hal::Status::kOk;
}

}  // namespace apprentice::sim
