// The teleop hand tracker (firmware/core/hand_tracker.h): an alpha-beta tracker whose
// position steps are the desired tool velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/core/hand_tracker.h"
#include "firmware/core/params.h"

namespace apprentice::fw {
namespace {

using Eigen::Vector3d;
constexpr double kDt = 1.0 / 30.0;

TEST(HandTracker, AlphaOneIsTheRawDifferenceOfSuccessiveSamples) {
  HandTracker t;
  t.reset(Vector3d(0.1, 0.2, 0.3));
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.01);
  Vector3d prev(0.1, 0.2, 0.3);
  for (int i = 0; i < 50; ++i) {
    const Vector3d h = prev + Vector3d(n(rng), n(rng), n(rng));
    const Vector3d v = t.update(h, kDt, 1.0);
    EXPECT_NEAR((v - (h - prev) / kDt).norm(), 0.0, 1e-9) << i;
    prev = h;
  }
}

TEST(HandTracker, FollowsAConstantVelocityWithoutLagAndTheToolFollowsTheHandOneToOne) {
  HandTracker t;
  t.reset(Vector3d::Zero());
  const Vector3d vel(0.0, 0.12, -0.05);
  Vector3d tool = Vector3d::Zero();
  for (int i = 1; i <= 90; ++i) tool += t.update(vel * (i * kDt), kDt, 0.5) * kDt;
  // Critically damped: after 3 s the velocity and the position match the hand's.
  EXPECT_NEAR((t.velocity_m_s() - vel).norm(), 0.0, 1e-6);
  EXPECT_NEAR((t.position_m() - vel * 3.0).norm(), 0.0, 1e-6);
  // The tool integrates the steps, so it ends where the hand is (no drift, no lag).
  EXPECT_NEAR((tool - vel * 3.0).norm(), 0.0, 1e-6);
  // The hand stops: the tool comes to rest where the hand stopped (overshoot under 1 cm).
  const Vector3d stop = vel * 3.0;
  double overshoot = 0;
  for (int i = 0; i < 60; ++i) {
    tool += t.update(stop, kDt, 0.5) * kDt;
    overshoot = std::max(overshoot, (tool - stop).dot(vel.normalized()));
  }
  EXPECT_LT(overshoot, 0.01);
  EXPECT_NEAR((tool - stop).norm(), 0.0, 1e-4);
}

TEST(HandTracker, SensorNoiseReachesTheVelocityWeakerThanRawDifferences) {
  // A hand at rest seen with 1 mm white noise per axis (the simulated glove's default).
  auto velocityNoise = [](double alpha) {
    HandTracker t;
    t.reset(Vector3d::Zero());
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 0.001);
    double s2 = 0;
    const int samples = 3000;
    for (int i = 0; i < samples; ++i) s2 += t.update(Vector3d(n(rng), n(rng), n(rng)), kDt, alpha).squaredNorm();
    return std::sqrt(s2 / samples / 3);  // per axis
  };
  const double raw = velocityNoise(1.0);
  EXPECT_NEAR(raw, std::sqrt(2.0) * 0.001 / kDt, 0.003);  // about 4.2 cm/s
  const double def = velocityNoise(paramInfo(Param::kTeleopFilterAlpha).default_value);
  EXPECT_LT(def, 0.45 * raw);
}

TEST(HandTracker, GainIsAParameterWithARange) {
  Param p;
  ASSERT_TRUE(findParam("teleop.filter_alpha", p));
  EXPECT_EQ(p, Param::kTeleopFilterAlpha);
  ParamTable table;
  EXPECT_FLOAT_EQ(table.get(p), 0.5f);
  EXPECT_TRUE(table.set(p, 1.0f));
  EXPECT_FALSE(table.set(p, 0.0f));
  EXPECT_FALSE(table.set(p, 1.5f));
  EXPECT_FALSE(table.set(p, NAN));
  EXPECT_FLOAT_EQ(table.get(p), 1.0f);
}

}  // namespace
}  // namespace apprentice::fw
