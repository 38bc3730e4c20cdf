// Where the simulated glove's hand motion comes from: a source of true (noise-free) sensor
// poses over time, a recorded keyframe motion and the built-in motion played when nothing
// else is.
#pragma once
#include <vector>

#include "hal/glove.h"

namespace apprentice::sim {

/// Poses of the four glove sensors at one instant of a human hand motion.
struct HandKeyframe {
  double time_s;  ///< since the start of the motion
  hal::SensorPose sensor[hal::kGloveSensors];
};

/// Where a SimGlove gets the human hand's motion from (the emulated person, a recording).
class HandMotionSource {
 public:
  virtual ~HandMotionSource() = default;
  /// Writes the true sensor poses at time t_s since the motion started (noise-free); returns
  /// false when the motion is over (then the glove holds its last pose).
  virtual bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) = 0;
};

/// A recorded motion: timestamped keyframes, linearly interpolated (positions) and slerped
/// (orientations) between them.
class KeyframeHandMotion final : public HandMotionSource {
 public:
  /// Throws apprentice::Error if empty, times are not strictly increasing from >= 0, or a
  /// pose is not finite or its quaternion not of unit norm (tolerance 1e-3).
  explicit KeyframeHandMotion(std::vector<HandKeyframe> frames);
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override;
  double duration_s() const { return frames_.back().time_s; }

 private:
  std::vector<HandKeyframe> frames_;
};

/// A hand holding still at one pose (a person who stopped moving).
class RestingHand final : public HandMotionSource {
 public:
  explicit RestingHand(const hal::SensorPose pose[hal::kGloveSensors]);
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override;

 private:
  hal::SensorPose pose_[hal::kGloveSensors];
};

/// The built-in motion played when nothing is loaded: a relaxed hand, palm down, sweeping
/// slowly over the table in front of the robot (period 8 s) while the fingers open and close
/// (period 4 s); it never ends.
class BuiltInHandMotion final : public HandMotionSource {
 public:
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override;
};

}  // namespace apprentice::sim
