#include "host/grasp/features.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::grasp {
namespace {

void setPose(link::Pose* s, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  s->set_x_m(p.x());
  s->set_y_m(p.y());
  s->set_z_m(p.z());
  s->set_qw(q.w());
  s->set_qx(q.x());
  s->set_qy(q.y());
  s->set_qz(q.z());
}

// A frame whose hand sits at `origin` with orientation q and whose fingertips are at the given
// hand-frame positions.
link::GloveSample handFrame(const Eigen::Vector3d& origin, const Eigen::Quaterniond& q,
                     const Eigen::Vector3d tips[3], uint64_t t_us = 0) {
  link::GloveSample f;
  f.set_time_us(t_us);
  setPose(f.add_sensors(), origin, q);
  for (int k = 0; k < 3; ++k) setPose(f.add_sensors(), origin + q * tips[k], q);
  return f;
}

TEST(FeaturesTest, Eq42IsTheTransposeOfTheZyxSensorRotation) {
  const double phi = 0.7, psi = -0.3, gamma = 1.1;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(gamma, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((handRotationFromEuler(phi, psi, gamma) - r.transpose()).norm(), 1e-12);
  const Eigen::Vector3d e = eulerAngles(r);
  EXPECT_NEAR(e(0), phi, 1e-12);
  EXPECT_NEAR(e(1), psi, 1e-12);
  EXPECT_NEAR(e(2), gamma, 1e-12);
}

TEST(FeaturesTest, FingertipFeaturesAreHandFramePositions) {
  const Eigen::Vector3d tips[3] = {{0.02, 0.08, -0.05}, {0.15, 0.02, -0.03}, {0.11, -0.04, -0.04}};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()));
  const auto p = fingertipFeatures(handFrame({0.4, -0.1, 0.2}, q, tips));
  for (int k = 0; k < 3; ++k) EXPECT_LT((p.segment<3>(3 * k) - tips[k]).norm(), 1e-12) << k;
  // Eq. 4.1 is invariant to where the hand is and how it is turned.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Quaterniond qr =
        Eigen::Quaterniond(Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    const auto p2 = fingertipFeatures(handFrame({u(rng), u(rng), u(rng)}, qr * q, tips));
    EXPECT_LT((p2 - p).norm(), 1e-12);
  }
  // Wrong sensor count is rejected.
  link::GloveSample bad = handFrame({0, 0, 0}, q, tips);
  bad.mutable_sensors()->RemoveLast();
  EXPECT_THROW(fingertipFeatures(bad), Error);
}

GloveRecording reach(const Eigen::Vector3d& shift, const Eigen::Quaterniond& turn) {
  GloveRecording rec;
  rec.set_rate_hz(30);
  const Eigen::Vector3d tips[3] = {{0.02, 0.08, -0.05}, {0.15, 0.02, -0.03}, {0.11, -0.04, -0.04}};
  for (int t = 0; t < 30; ++t) {
    const double s = t / 29.0;
    const Eigen::Vector3d p(0.1 + 0.3 * s, -0.2 + 0.2 * s * s, 0.1 + 0.05 * std::sin(3 * s));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(1.2 * (1 - s), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.5 * s, Eigen::Vector3d::UnitX()));
    *rec.add_frames() = handFrame(turn * p + shift, turn * q, tips, static_cast<uint64_t>(t) * 33333);
  }
  return rec;
}

TEST(FeaturesTest, ArmStateIsRelativeToTheFinalHandPose) {
  const GloveRecording a = reach({0, 0, 0}, Eigen::Quaterniond::Identity());
  const Eigen::MatrixXd s = armStateTrajectory(a);
  ASSERT_EQ(s.rows(), 30);
  ASSERT_EQ(s.cols(), kArmStateDim);
  EXPECT_LT(s.row(29).head(6).norm(), 1e-12);  // the final pose is the origin
  // Start: azimuth relative to the end is +1.2 rad about z (the roll of 0.5 undone).
  EXPECT_GT(s(0, 0) * s(0, 0) + s(0, 1) * s(0, 1), 0.1);
  // The same reach done elsewhere, turned, gives the same ArmStates (4.3.5.1).
  const GloveRecording b =
      reach({0.3, -0.5, 0.2}, Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.3, 0.4, 0.8).normalized())));
  EXPECT_LT((armStateTrajectory(b) - s).norm(), 1e-9);
  // Velocities are the derivatives of the positions: constant-rate check in the middle.
  const double v = (s(16, 0) - s(14, 0)) * 30 / 2;
  EXPECT_NEAR(s(15, 6), v, 1e-12);
}

TEST(FeaturesTest, ResampleKeepsEndsAndInterpolates) {
  Eigen::MatrixXd x(3, 1);
  x << 0, 1, 4;
  const Eigen::MatrixXd r = resample(x, 5);
  ASSERT_EQ(r.rows(), 5);
  EXPECT_DOUBLE_EQ(r(0, 0), 0);
  EXPECT_DOUBLE_EQ(r(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(r(2, 0), 1);
  EXPECT_DOUBLE_EQ(r(3, 0), 2.5);
  EXPECT_DOUBLE_EQ(r(4, 0), 4);
  EXPECT_THROW(resample(x, 1), Error);
  EXPECT_THROW(resample(Eigen::MatrixXd(0, 1), 5), Error);
}

Eigen::VectorXd smoothTrajectory(int n) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = std::sin(2 * M_PI * i / n) + 0.3 * std::cos(4 * M_PI * i / n);
  return x;
}

TEST(FeaturesTest, DftMatchesEq45) {
  // x(n) = cos(2 pi n / N): X(1) = 1/2, X(2) = 0.
  Eigen::VectorXd x(20);
  for (int i = 0; i < 20; ++i) x(i) = std::cos(2 * M_PI * i / 20);
  const auto c = dftComponents(x, 2);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].real(), 0.5, 1e-12);
  EXPECT_NEAR(c[0].imag(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(c[1]), 0.0, 1e-12);
  EXPECT_THROW(dftComponents(x, 0), Error);
  EXPECT_THROW(dftComponents(x, 20), Error);
}

TEST(FeaturesTest, DftDistanceIgnoresShiftsInSpace) {
  const Eigen::VectorXd x = smoothTrajectory(20);
  const Eigen::VectorXd shifted = x.array() + 0.05;  // the same path, 5 cm off
  EXPECT_NEAR(dftDistance(x, shifted, 2), 0.0, 1e-15);
  EXPECT_NEAR(euclideanDistance(x, shifted), 0.05 * std::sqrt(20.0), 1e-12);
}

TEST(FeaturesTest, DftDistanceIsRobustToShiftsInTime) {
  const int n = 20;
  // A motion with fine detail (a fast tremor on top of the reach), the same motion one sample
  // later (circularly), and a different reach with the same tremor.
  Eigen::VectorXd x(n), late(n), other(n);
  auto tremor = [&](int i) { return 0.3 * std::sin(2 * M_PI * 7 * i / n); };
  for (int i = 0; i < n; ++i) {
    x(i) = std::sin(2 * M_PI * i / n) + 0.3 * std::cos(4 * M_PI * i / n) + tremor(i);
    other(i) = std::cos(2 * M_PI * i / n) + 0.3 * std::sin(4 * M_PI * i / n) + tremor(i);
  }
  for (int i = 0; i < n; ++i) late(i) = x((i + n - 1) % n);
  // The magnitudes of the components do not change at all under a circular time shift ...
  const auto cx = dftComponents(x, 2), cl = dftComponents(late, 2);
  for (int mu = 0; mu < 2; ++mu) EXPECT_NEAR(std::abs(cx[mu]), std::abs(cl[mu]), 1e-12);
  // ... and the low-frequency distance of eq. 4.6 sees the late copy as far closer than
  // another motion, whereas to the Euclidean distance of eq. 4.4 the shifted tremor makes the
  // late copy look much more like a different motion.
  const double dft_ratio = dftDistance(x, late, 2) / dftDistance(x, other, 2);
  const double euclid_ratio =
      std::pow(euclideanDistance(x, late), 2) / std::pow(euclideanDistance(x, other), 2);
  EXPECT_LT(dft_ratio, 0.1);
  EXPECT_GT(euclid_ratio, 0.15);
  EXPECT_LT(2 * dft_ratio, euclid_ratio);
}

}  // namespace
}  // namespace apprentice::grasp
