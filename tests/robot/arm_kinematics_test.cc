// The host's forward kinematics of the arm, and the flange poses of the wrist camera's hand-eye
// calibration: where they look, and that their rotations determine the camera's place on the
// flange (turns of tens of degrees about many axes).
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "host/robot/arm_kinematics.h"
#include "host/robot/camera_setup.h"
#include "host/robot/demo.h"
#include "sim/robot/ur5_parameters.h"

namespace apprentice::robot {
namespace {

TEST(ArmKinematics, HomeTcpIsWhereTheSimulatorsModelPutsIt) {
  // sim/robot/ur5_parameters.h: home has the tool pointing straight down, TCP at
  // (-0.487, -0.109, 0.282).
  const Eigen::Isometry3d tcp = tcpOfFlange(flangePose(homeJoints()));
  EXPECT_NEAR(tcp.translation().x(), -0.487, 5e-4);
  EXPECT_NEAR(tcp.translation().y(), -0.109, 5e-4);
  EXPECT_NEAR(tcp.translation().z(), 0.282, 5e-4);
  EXPECT_NEAR(tcp.linear().col(2).z(), -1.0, 1e-6);
  EXPECT_DOUBLE_EQ(kTcpOffsetZ_m, sim::ur5::kTcpOffsetZ_m);
  EXPECT_TRUE(flangeOfTcp(tcp).isApprox(flangePose(homeJoints()), 1e-12));
}

TEST(ArmKinematics, AgreesWithTheSimulatorsDenavitHartenbergNumbers) {
  // The chain of sim/robot/ur5_parameters.h at a spread of postures: the host's copy of the
  // numbers must be the simulator's.
  for (int k = 0; k < 20; ++k) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[size_t(i)] = std::sin(1.3 * k + 0.7 * i) * 2.5;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 6; ++i)
      T = T * Eigen::AngleAxisd(q[size_t(i)], Eigen::Vector3d::UnitZ()) *
          Eigen::Translation3d(0, 0, sim::ur5::kDhD_m[i]) * Eigen::Translation3d(sim::ur5::kDhA_m[i], 0, 0) *
          Eigen::AngleAxisd(sim::ur5::kDhAlpha_rad[i], Eigen::Vector3d::UnitX());
    EXPECT_TRUE(flangePose(q).isApprox(T, 1e-12)) << k;
  }
}

TEST(ArmKinematics, EachJointTurnsTheFlangeAboutItsOwnAxis) {
  // Turning the base joint turns the flange about the base z axis, by the same angle.
  Joints q = homeJoints();
  const Eigen::Isometry3d a = flangePose(q);
  q[0] += 0.3;
  const Eigen::Isometry3d b = flangePose(q);
  const Eigen::Isometry3d turn(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(b.isApprox(turn * a, 1e-9));
  // The last joint turns the flange about its own z axis and leaves its origin.
  q = homeJoints();
  q[5] += 0.5;
  const Eigen::Isometry3d c = flangePose(q);
  EXPECT_LT((c.translation() - a.translation()).norm(), 1e-12);
  EXPECT_TRUE(c.linear().isApprox(a.linear() * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                  1e-12));
  // Wrist facing up: the tool axis points up.
  EXPECT_NEAR(flangePose(wristFacingUpJoints()).linear().col(2).z(), 1.0, 1e-6);
}

TEST(ArmKinematics, JointsOfTelemetryNeedsSix) {
  link::Telemetry t;
  for (int i = 0; i < 5; ++i) t.add_position_rad(0.1f * float(i));
  EXPECT_THROW(jointsOf(t), Error);
  t.add_position_rad(0.5f);
  EXPECT_FLOAT_EQ(float(jointsOf(t)[5]), 0.5f);
}

TEST(WristCameraSetup, FlangePosesLookAtTheBoardFromManyDirections) {
  CameraSetupOptions o;
  const Eigen::Vector3d centre(-0.50, -0.09, 0.002);
  const auto poses = handEyeFlangePoses(centre, o);
  ASSERT_EQ(int(poses.size()), o.hand_eye_views);
  double largest_tilt = 0;
  for (const Eigen::Isometry3d& X : poses) {
    // The tool axis passes through the board's centre at the set distance.
    const Eigen::Vector3d axis = X.linear().col(2);
    EXPECT_LT((X.translation() + o.hand_eye_distance_m * axis - centre).norm(), 1e-9);
    const double tilt = std::acos(-axis.z()) * 180 / M_PI;
    EXPECT_LE(tilt, o.hand_eye_max_tilt_deg + 1e-9);
    largest_tilt = std::max(largest_tilt, tilt);
  }
  EXPECT_NEAR(largest_tilt, o.hand_eye_max_tilt_deg, 1e-6);
  // Turns between views of tens of degrees, about axes that point every which way: some
  // pair of rotation axes is at least 60 degrees apart, and most turns exceed 20 degrees.
  int large = 0, pairs = 0;
  double widest_axes_deg = 0;
  std::vector<Eigen::Vector3d> axes;
  for (size_t i = 0; i < poses.size(); ++i)
    for (size_t j = i + 1; j < poses.size(); ++j) {
      const Eigen::AngleAxisd a(poses[i].linear().transpose() * poses[j].linear());
      ++pairs;
      if (a.angle() > 20 * M_PI / 180) {
        ++large;
        axes.push_back(a.axis());
      }
    }
  for (size_t i = 0; i < axes.size(); ++i)
    for (size_t j = i + 1; j < axes.size(); ++j)
      widest_axes_deg = std::max(widest_axes_deg, std::acos(std::abs(axes[i].dot(axes[j]))) * 180 / M_PI);
  EXPECT_GT(large, pairs / 2);
  EXPECT_GT(widest_axes_deg, 60.0);

  for (int views : {3, 41}) {
    CameraSetupOptions bad;
    bad.hand_eye_views = views;
    EXPECT_THROW(handEyeFlangePoses(centre, bad), Error) << views;
  }
  CameraSetupOptions tilted;
  tilted.hand_eye_max_tilt_deg = 80;
  EXPECT_THROW(handEyeFlangePoses(centre, tilted), Error);
}

}  // namespace
}  // namespace apprentice::robot
