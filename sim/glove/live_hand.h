// A hand whose poses come from outside the simulator while it runs: a script, another model of
// a person, a tracking device. The sim endpoint hands the poses over with the sender's time
// stamps; the glove plays the latest one (with its own sensor noise) until a newer one comes.
#pragma once
#include <cstdint>
#include <memory>
#include <utility>

#include "hal/glove.h"
#include "proto/sim.pb.h"
#include "sim/glove/hand_motion.h"

namespace apprentice::sim {

class LiveHand {
 public:
  /// Starts holding `pose` (the glove's last true pose, so the hand does not jump).
  explicit LiveHand(const hal::SensorPose pose[hal::kGloveSensors]);
  /// Takes the poses of a request, oldest first: each one newer (by its time stamp) than the
  /// latest taken becomes the latest, the others are counted as stale. Checks every pose
  /// first and throws apprentice::Error naming the one at fault, taking none, unless each has
  /// exactly four sensors with finite positions within 5 m of the base and unit quaternions
  /// (tolerance 1e-3; normalized).
  void take(const LiveGlove& request);
  void poseNow(hal::SensorPose out[hal::kGloveSensors]) const;
  LiveGloveStatus status() const;

 private:
  hal::SensorPose pose_[hal::kGloveSensors];
  bool any_ = false;
  uint64_t latest_us_ = 0;
  uint32_t received_ = 0, stale_ = 0;
};

/// Plays a shared LiveHand on the glove: the board keeps handing it poses while the glove owns
/// the source. Never ends.
class LiveHandMotion final : public HandMotionSource {
 public:
  explicit LiveHandMotion(std::shared_ptr<const LiveHand> hand) : hand_(std::move(hand)) {}
  bool poseAt(double, hal::SensorPose out[hal::kGloveSensors]) override {
    hand_->poseNow(out);
    return true;
  }

 private:
  std::shared_ptr<const LiveHand> hand_;
};

}  // namespace apprentice::sim
