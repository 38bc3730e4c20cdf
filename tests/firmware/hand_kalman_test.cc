// The teleop hand filter (firmware/core/hand_kalman.h): a constant-velocity Kalman filter of
// the back-of-hand sensor that estimates the glove's noise from the samples.
#include "firmware/core/hand_kalman.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/core/hand_tracker.h"
#include "firmware/core/params.h"

namespace apprentice::fw {
namespace {

using Eigen::Vector3d;
constexpr double kDt = 1.0 / 30.0;

/// A hand moving at `velocity` seen with white noise of `noise_m` per axis, at 30 Hz with
/// `jitter_s` of uniform jitter on the sample instants; returns the filter's velocity error
/// (RMS per axis) over the last `samples` - 60 samples.
double velocityError(HandKalman& k, const HandKalman::Settings& s, double noise_m, const Vector3d& velocity,
                     int samples, double jitter_s = 0.0, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_m);
  std::uniform_real_distribution<double> j(-jitter_s, jitter_s);
  k.reset(Vector3d::Zero());
  double t_prev = 0, e2 = 0;
  int counted = 0;
  for (int i = 1; i <= samples; ++i) {
    const double t = i * kDt + j(rng);
    const Vector3d v = k.update(velocity * t + Vector3d(n(rng), n(rng), n(rng)), t - t_prev, s);
    t_prev = t;
    if (i > 60) {
      e2 += (v - velocity).squaredNorm();
      ++counted;
    }
  }
  return std::sqrt(e2 / counted / 3);
}

TEST(HandKalman, EstimatesTheGlovesNoiseFromTheSamples) {
  for (double noise : {0.001, 0.005, 0.02}) {
    HandKalman k;
    velocityError(k, {}, noise, Vector3d(0.0, 0.12, -0.03), 600);
    EXPECT_NEAR(k.noise_m(), noise, 0.12 * noise) << noise;
  }
  // Samples that do not come exactly 1/30 s apart: the divided differences account for it.
  HandKalman k;
  velocityError(k, {}, 0.01, Vector3d(0.1, 0.0, 0.0), 600, 0.008);
  EXPECT_NEAR(k.noise_m(), 0.01, 0.0015);
}

TEST(HandKalman, FollowsAConstantVelocityAndItsNoiseIsWeakerThanTheAlphaBetaTrackers) {
  // No noise: the velocity converges to the hand's.
  HandKalman clean;
  EXPECT_LT(velocityError(clean, {}, 0.0, Vector3d(0.0, 0.12, 0.0), 300), 0.005);
  EXPECT_NEAR((clean.velocity_m_s() - Vector3d(0.0, 0.12, 0.0)).norm(), 0.0, 1e-3);
  // 2 cm of white noise (the thesis's input device): the alpha-beta tracker's velocity at its
  // default gain carries over 30 cm/s of noise per axis; the Kalman filter's a small share.
  HandTracker tracker;
  tracker.reset(Vector3d::Zero());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.02);
  double e2 = 0;
  for (int i = 1; i <= 600; ++i) {
    const Vector3d v = tracker.update(Vector3d(0, 0.12 * i * kDt, 0) + Vector3d(n(rng), n(rng), n(rng)), kDt,
                                      paramInfo(Param::kTeleopFilterAlpha).default_value);
    e2 += (v - Vector3d(0, 0.12, 0)).squaredNorm();
  }
  const double tracker_error = std::sqrt(e2 / 600 / 3);
  HandKalman k;
  const double kalman_error = velocityError(k, {}, 0.02, Vector3d(0.0, 0.12, 0.0), 600);
  EXPECT_GT(tracker_error, 0.3);
  EXPECT_LT(kalman_error, 0.06);
  EXPECT_LT(kalman_error, 0.2 * tracker_error);
}

TEST(HandKalman, AKnownNoiseIsUsedAndTheEstimateIsBounded) {
  HandKalman::Settings s;
  s.noise_m = 0.004;
  HandKalman k;
  velocityError(k, s, 0.02, Vector3d::Zero(), 200);
  EXPECT_NEAR(k.noise_m(), 0.004, 1e-12);
  EXPECT_NEAR(k.estimatedNoise_m(), 0.02, 0.004);
  // A glove that jumps by metres: the estimate stays at its bound, the state stays finite.
  HandKalman wild;
  wild.reset(Vector3d::Zero());
  for (int i = 1; i <= 100; ++i) wild.update(Vector3d((i % 2) * 5.0, 0, 0), kDt, {});
  EXPECT_LE(wild.noise_m(), HandKalman::kMaxNoise_m + 1e-12);
  EXPECT_TRUE(wild.position_m().allFinite());
  EXPECT_TRUE(wild.velocity_m_s().allFinite());
}

TEST(HandKalman, ItsSettingsAreParameters) {
  ParamTable table;
  Param p;
  ASSERT_TRUE(findParam("teleop.filter", p));
  EXPECT_FLOAT_EQ(table.get(p), 1.0f);  // the Kalman filter by default
  ASSERT_TRUE(findParam("teleop.hand_accel_m_s2", p));
  EXPECT_FLOAT_EQ(table.get(p), 1.0f);
  EXPECT_FALSE(table.set(p, 0.0f));
  ASSERT_TRUE(findParam("teleop.hand_noise_m", p));
  EXPECT_FLOAT_EQ(table.get(p), 0.0f);  // estimated
  EXPECT_TRUE(table.set(p, 0.02f));
  EXPECT_FALSE(table.set(p, 0.1f));
}

}  // namespace
}  // namespace apprentice::fw
