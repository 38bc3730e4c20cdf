// The hand's motion from the glove's noisy 30 Hz back-of-hand samples: a Kalman filter with a
// constant-velocity model per axis (state: position and velocity; the hand's acceleration is
// white noise of std accel_m_s2, the discrete white-noise-acceleration model) and a white
// measurement noise whose level the filter estimates from the samples themselves.
//
// The noise estimate: for white noise of std sigma on samples h0, h1, h2, the second divided
// difference e = ((h2 - h1) / dt2 - (h1 - h0) / dt1) x (dt1 + dt2) / 2 has variance
// c x sigma^2 with c = ((dt1 + dt2) / 2)^2 (1/dt2^2 + (1/dt1 + 1/dt2)^2 + 1/dt1^2), which is 6
// for evenly spaced samples; a hand's own acceleration adds (a dt^2)^2, about a millimetre
// squared at 1 m/s^2 and 30 Hz, so e^2 / c over the three axes, averaged over noise_time_s,
// is the sensor's variance. A glove known to the operator can be given instead (noise_m > 0).
//
// The three axes share one 2 x 2 covariance (the noise is the same per axis). What the tool
// follows is the filter's velocity estimate, the operator's desired input velocity: not the
// filtered position's step per sample, which carries the position correction (the gain times
// the innovation, under a third of the sensor noise per sample at 2 cm of noise) as a
// velocity of several dm/s. The tool then moves with the hand's motion but drifts slowly
// against the hand's position, which the operator, who watches the tool, steers out as they
// steer out their own drift. No allocation.
#pragma once
#include <Eigen/Core>

namespace apprentice::fw {

class HandKalman {
 public:
  struct Settings {
    double accel_m_s2 = 1.0;   ///< std of the hand's acceleration (process noise), > 0
    double noise_m = 0.0;      ///< the sensor's noise std per axis; 0: estimated
    double noise_time_s = 2.0; ///< averaging time of the estimate
  };
  /// The estimate stays in [kMinNoise_m, kMaxNoise_m].
  static constexpr double kMinNoise_m = 0.0002;
  static constexpr double kMaxNoise_m = 0.05;

  /// Starts at the hand position p, at rest, with the position known to `prior_noise_m`
  /// (and the estimate of the sensor noise starting there too).
  void reset(const Eigen::Vector3d& p, double prior_noise_m = 0.001);

  /// One sample h, dt_s (> 0) after the previous one. Returns the velocity estimate.
  Eigen::Vector3d update(const Eigen::Vector3d& h, double dt_s, const Settings& s);

  const Eigen::Vector3d& position_m() const { return x_; }
  const Eigen::Vector3d& velocity_m_s() const { return v_; }
  /// The sensor noise std the last update used (the estimate, or the given one).
  double noise_m() const;
  /// The estimate from the samples (kept up to date when a noise is given too).
  double estimatedNoise_m() const;
  /// The filter's own position uncertainty (std per axis).
  double positionStd_m() const;

 private:
  void estimateNoise(const Eigen::Vector3d& h, double dt_s, const Settings& s);

  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  double p00_ = 0, p01_ = 0, p11_ = 0;  // covariance of (position, velocity), per axis
  // The last two raw samples and the interval between them, for the noise estimate.
  Eigen::Vector3d h1_ = Eigen::Vector3d::Zero(), h0_ = Eigen::Vector3d::Zero();
  double dt1_ = 0;
  int raw_ = 0;        // raw samples seen (saturates at 3)
  int estimates_ = 0;  // second differences averaged (saturates)
  double noise_var_ = 1e-6;
  double noise_used_var_ = 1e-6;
};

}  // namespace apprentice::fw
