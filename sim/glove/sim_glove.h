// The simulated data glove: a HAL glove that samples a hand motion at 30 Hz and adds sensor
// noise, either white per sensor or a magnetic tracker's (tracker_noise.h).
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "hal/clock.h"
#include "hal/glove.h"
#include "sim/glove/hand_motion.h"
#include "sim/glove/tracker_noise.h"

namespace apprentice::sim {

/// The data glove (thesis 4.1.1): samples the hand motion at 30 Hz of simulated time and adds
/// seeded Gaussian position noise (default 1.5 cm per axis, as the magnetic trackers' 1-2 cm).
class SimGlove final : public hal::Glove {
 public:
  /// Throws apprentice::Error if noise_m is negative or not finite.
  SimGlove(const hal::Clock& clock, uint64_t seed = 1, double noise_m = 0.015);
  /// Plays `source` from the current time on; nullptr returns to the built-in motion.
  void load(std::unique_ptr<HandMotionSource> source);
  /// The sensor's white position noise std per axis from the next sample on. Throws
  /// apprentice::Error if negative or not finite.
  void setNoise(double noise_m);
  /// A magnetic tracker's error from the next sample on: slow errors shared by the four
  /// sensors and each sensor's own, white jitter, and the back-of-hand orientation error.
  /// Throws apprentice::Error if a parameter is negative or not finite, or the correlation
  /// time is not positive.
  void setTrackerNoise(const GloveNoise& noise);
  /// Restarts the noise's random stream from seed (a demonstration's glove noise then depends
  /// on the demonstration, not on what the glove did before).
  void reseed(uint64_t seed);
  /// The white noise std per axis (0 while the tracker model is on).
  double noise_m() const { return noise_m_; }
  /// The tracker model in use, if any.
  const std::optional<GloveNoise>& trackerNoise() const { return tracker_; }
  /// The true (noise-free) pose of sensor s at the last sample taken; a new hand motion can
  /// start from it so the glove does not jump.
  const hal::SensorPose& lastTruePose(int s) const { return last_[s]; }
  /// All four of them, in sensor order.
  const hal::SensorPose* lastTruePoses() const { return last_; }
  /// The newest sample when a 30 Hz sample instant has passed since the last read; kNoData
  /// otherwise. Samples missed between reads are skipped (the tracker keeps no queue).
  hal::Status read(hal::GloveReading& out) override;

 private:
  void addTrackerError(hal::GloveReading& reading);

  const hal::Clock& clock_;
  std::unique_ptr<HandMotionSource> source_;
  BuiltInHandMotion builtin_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  double noise_m_ = 0.0;
  std::optional<GloveNoise> tracker_;
  // The tracker's slow errors: shared, per sensor, orientation (built by setTrackerNoise).
  std::vector<GaussMarkov3> tracker_state_;
  uint64_t start_us_ = 0;
  uint64_t last_read_us_ = 0;
  uint64_t next_sample_ = 0;  // index of the next 30 Hz sample instant since start_us_
  hal::SensorPose last_[hal::kGloveSensors]{};
};

}  // namespace apprentice::sim
