#include "sim/glove/live_hand.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace apprentice::sim {

LiveHand::LiveHand(const hal::SensorPose pose[hal::kGloveSensors]) {
  for (int s = 0; s < hal::kGloveSensors; ++s) pose_[s] = pose[s];
}

void LiveHand::take(const LiveGlove& r) {
  // Everything is checked before anything is taken.
  for (int i = 0; i < r.poses_size(); ++i) {
    const LiveHandPose& p = r.poses(i);
    const std::string who = "live_glove pose " + std::to_string(i);
    if (p.sensors_size() != hal::kGloveSensors)
      throw Error(who + ": " + std::to_string(p.sensors_size()) + " sensors (4 expected: back of hand, thumb, index, little)");
    for (int s = 0; s < p.sensors_size(); ++s) {
      const link::Pose& q = p.sensors(s);
      const double v[7] = {q.x_m(), q.y_m(), q.z_m(), q.qw(), q.qx(), q.qy(), q.qz()};
      for (double x : v)
        if (!std::isfinite(x)) throw Error(who + ", sensor " + std::to_string(s) + ": not finite");
      if (std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > 5.0)
        throw Error(who + ", sensor " + std::to_string(s) + ": more than 5 m from the base");
      const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
      if (std::abs(norm - 1.0) > 1e-3)
        throw Error(who + ", sensor " + std::to_string(s) + ": quaternion of norm " + std::to_string(norm) + ", not 1");
    }
  }
  for (const LiveHandPose& p : r.poses()) {
    ++received_;
    if (any_ && p.time_us() <= latest_us_) {
      ++stale_;
      continue;
    }
    any_ = true;
    latest_us_ = p.time_us();
    for (int s = 0; s < hal::kGloveSensors; ++s) {
      const link::Pose& q = p.sensors(s);
      const double norm = std::sqrt(q.qw() * q.qw() + q.qx() * q.qx() + q.qy() * q.qy() + q.qz() * q.qz());
      pose_[s] = hal::SensorPose{{q.x_m(), q.y_m(), q.z_m()}, {q.qw() / norm, q.qx() / norm, q.qy() / norm, q.qz() / norm}};
    }
  }
}

void LiveHand::poseNow(hal::SensorPose out[hal::kGloveSensors]) const {
  for (int s = 0; s < hal::kGloveSensors; ++s) out[s] = pose_[s];
}

LiveGloveStatus LiveHand::status() const {
  LiveGloveStatus s;
  s.set_received(received_);
  s.set_stale(stale_);
  s.set_latest_time_us(latest_us_);
  return s;
}

}  // namespace apprentice::sim
