// The operator's desired tool velocity from the glove's back-of-hand sensor (thesis 2.5:
// "the movements of the operator measured by the NOB sensor were used to extract a desired
// input velocity"): an alpha-beta tracker of the hand position (constant-velocity model,
// critically damped, beta = alpha^2 / (2 - alpha)). The velocity is the tracked position's
// step per sample, so the tool still follows the hand's displacement one to one, but the
// sensor's white noise reaches the velocity weaker (under half of it at alpha 0.5, test
// HandTracker.SensorNoiseReachesTheVelocityWeakerThanRawDifferences). That matters for eq. 2.2,
// which keeps the input speed: raw differences of a 30 Hz tracker with 1 mm noise carry
// about 4 cm/s of noise per axis, which eq. 2.2 turns into motion along the fixture.
// alpha = 1 is the raw difference of successive samples. No allocation.
#pragma once
#include <Eigen/Core>

namespace apprentice::fw {

class HandTracker {
 public:
  /// Starts tracking at the hand position p, at rest.
  void reset(const Eigen::Vector3d& p) {
    x_ = p;
    v_.setZero();
  }

  /// One sample h, dt_s (> 0) after the previous one, with gain alpha in (0, 1]. Returns the
  /// desired velocity: the tracked position's step over dt_s.
  Eigen::Vector3d update(const Eigen::Vector3d& h, double dt_s, double alpha) {
    const Eigen::Vector3d predicted = x_ + v_ * dt_s;
    const Eigen::Vector3d residual = h - predicted;
    const Eigen::Vector3d x = predicted + alpha * residual;
    v_ += (alpha * alpha / (2.0 - alpha) / dt_s) * residual;
    const Eigen::Vector3d step = (x - x_) / dt_s;
    x_ = x;
    return step;
  }

  const Eigen::Vector3d& position_m() const { return x_; }
  const Eigen::Vector3d& velocity_m_s() const { return v_; }

 private:
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
};

}  // namespace apprentice::fw
