// How a magnetic tracker glove measures (thesis 4.1.1, 4.3.6.3): its error is mostly field
// distortion, which varies slowly in space and time, so sensors a hand's width apart share
// most of it; the rest is each sensor's own slow error and a little white jitter. Used by the
// grasp emulator's recordings and by the simulated glove.
#pragma once
#include <cmath>
#include <random>

#include <Eigen/Core>

namespace apprentice::sim {

/// The tracker's error model. The defaults give each sensor an absolute error of about 1 cm
/// per axis (thesis 4.3.6.3: "up to 1 or 2 cm"), of which the fingertip features, being
/// relative to the back-of-hand sensor, see the per-sensor part only.
struct GloveNoise {
  double common_sigma_m = 0.008;      ///< per-axis std of the error all four sensors share
  double sensor_sigma_m = 0.004;      ///< per-axis std of each sensor's own slow error
  double position_jitter_m = 0.0015;  ///< per-axis white jitter per sensor
  double correlation_time_s = 0.3;    ///< time constant of the slow errors
  double orientation_sigma_rad = 0.015;  ///< back-of-hand orientation error (per axis)
  /// Total per-axis std of one sensor's position error (m).
  double sensorAxisSigma() const {
    return std::sqrt(common_sigma_m * common_sigma_m + sensor_sigma_m * sensor_sigma_m +
                     position_jitter_m * position_jitter_m);
  }
};

/// A slowly varying error: a first-order Gauss-Markov process per axis with stationary std
/// sigma and time constant tau, sampled every dt (started from its stationary distribution).
struct GaussMarkov3 {
  Eigen::Vector3d x;
  double phi, drive;
  GaussMarkov3(double sigma, double dt, double tau, std::mt19937_64& rng)
      : phi(std::exp(-dt / tau)), drive(sigma * std::sqrt(1 - phi * phi)) {
    std::normal_distribution<double> n(0, sigma);
    x = {n(rng), n(rng), n(rng)};
  }
  const Eigen::Vector3d& step(std::mt19937_64& rng) {
    std::normal_distribution<double> n(0, drive);
    x = phi * x + Eigen::Vector3d(n(rng), n(rng), n(rng));
    return x;
  }
};

}  // namespace apprentice::sim
