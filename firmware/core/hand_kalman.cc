#include "firmware/core/hand_kalman.h"

#include <math.h>

namespace apprentice::fw {

namespace {
/// The velocity's std at reset: the hand is taken to rest, give or take this (m/s).
constexpr double kRestVelocityStd_m_s = 0.05;
double clampNoise(double s) {
  return s < HandKalman::kMinNoise_m ? HandKalman::kMinNoise_m : s > HandKalman::kMaxNoise_m ? HandKalman::kMaxNoise_m : s;
}
}  // namespace

void HandKalman::reset(const Eigen::Vector3d& p, double prior_noise_m) {
  const double s = clampNoise(isfinite(prior_noise_m) ? prior_noise_m : kMinNoise_m);
  x_ = p;
  v_.setZero();
  p00_ = s * s;
  p01_ = 0;
  p11_ = kRestVelocityStd_m_s * kRestVelocityStd_m_s;
  h1_ = p;
  raw_ = 1;
  dt1_ = 0;
  estimates_ = 0;
  noise_var_ = s * s;
  noise_used_var_ = s * s;
}

double HandKalman::noise_m() const { return sqrt(noise_used_var_); }

double HandKalman::estimatedNoise_m() const { return sqrt(noise_var_); }

double HandKalman::positionStd_m() const { return sqrt(p00_); }

void HandKalman::estimateNoise(const Eigen::Vector3d& h, double dt, const Settings& s) {
  if (raw_ >= 2 && dt1_ > 0) {
    const double d1 = dt1_, d2 = dt;
    const Eigen::Vector3d e = ((h - h1_) / d2 - (h1_ - h0_) / d1) * (0.5 * (d1 + d2));
    const double m = 0.5 * (d1 + d2);
    const double c = m * m * (1.0 / (d2 * d2) + (1.0 / d1 + 1.0 / d2) * (1.0 / d1 + 1.0 / d2) + 1.0 / (d1 * d1));
    const double sample = e.squaredNorm() / (3.0 * c);
    // A running mean over the first noise_time_s, then exponential forgetting over it.
    const double span = s.noise_time_s > dt ? s.noise_time_s / dt : 1.0;
    if (estimates_ < 1000000) ++estimates_;
    const double w = estimates_ < span ? 1.0 / estimates_ : 1.0 / span;
    noise_var_ += w * (sample - noise_var_);
    const double sd = clampNoise(sqrt(noise_var_));
    noise_var_ = sd * sd;
  }
  h0_ = h1_;
  h1_ = h;
  dt1_ = dt;
  if (raw_ < 3) ++raw_;
}

Eigen::Vector3d HandKalman::update(const Eigen::Vector3d& h, double dt, const Settings& s) {
  estimateNoise(h, dt, s);
  const double r = s.noise_m > 0 ? clampNoise(s.noise_m) * clampNoise(s.noise_m) : noise_var_;
  noise_used_var_ = r;
  // Predict: x += v dt; P = F P F' + Q, Q of white acceleration over one interval.
  const double q = s.accel_m_s2 * s.accel_m_s2;
  const double dt2 = dt * dt;
  const double n00 = p00_ + 2 * dt * p01_ + dt2 * p11_ + q * dt2 * dt2 / 4;
  const double n01 = p01_ + dt * p11_ + q * dt2 * dt / 2;
  const double n11 = p11_ + q * dt2;
  const Eigen::Vector3d x_pred = x_ + v_ * dt;
  // Update with the position measurement.
  const double sum = n00 + r;
  const double k0 = n00 / sum, k1 = n01 / sum;
  const Eigen::Vector3d residual = h - x_pred;
  const Eigen::Vector3d x = x_pred + k0 * residual;
  v_ += k1 * residual;
  p00_ = (1 - k0) * n00;
  p01_ = (1 - k0) * n01;
  p11_ = n11 - k1 * n01;
  x_ = x;
  return v_;
}

}  // namespace apprentice::fw
