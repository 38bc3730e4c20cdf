// SimWorld built up piece by piece: the arm alone (kinematics, gravity, free motion), the
// gripper, the table and objects, scene validation.
#include "sim/robot/sim_world.h"
#include "tests/sim/test_objects.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"
#include "tests/sim/test_postures.h"

namespace apprentice::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Independent standard-DH forward kinematics (row-major 4x4), for checking Simbody's model.
void dhForward(const double q[6], double T[4][4]) {
  double A[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(ur5::kDhAlpha_rad[i]), sa = std::sin(ur5::kDhAlpha_rad[i]);
    const double a = ur5::kDhA_m[i], d = ur5::kDhD_m[i];
    const double Ti[4][4] = {{ct, -st * ca, st * sa, a * ct},
                             {st, ct * ca, -ct * sa, a * st},
                             {0, sa, ca, d},
                             {0, 0, 0, 1}};
    double R[4][4];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        R[r][c] = 0;
        for (int k = 0; k < 4; ++k) R[r][c] += A[r][k] * Ti[k][c];
      }
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) A[r][c] = R[r][c];
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T[r][c] = A[r][c];
}

SceneObject box(const std::string& name, double x, double y, double sx, double sy, double sz,
                double mass) {
  return testing::restingObject(name, SceneObject::SHAPE_BOX, x, y, sx, sy, sz, mass);
}

TEST(WorldArm, HomeToolPoseMatchesTheIssue) {
  SimWorld w;
  const RigidPose p = w.toolPose();
  EXPECT_NEAR(p.position_m[0], -0.487, 1e-3);
  EXPECT_NEAR(p.position_m[1], -0.109, 1e-3);
  EXPECT_NEAR(p.position_m[2], 0.282, 1e-3);
  // Tool z (third column) straight down.
  EXPECT_NEAR(p.rotation[2][2], -1.0, 1e-5);
}

TEST(WorldArm, ToolPoseAgreesWithDenavitHartenberg) {
  SimWorld w;
  const double qs[3][6] = {{0.3, -1.0, 1.2, -0.4, 0.9, 2.0},
                           {-2.0, -0.5, -2.5, 1.5, -1.0, -3.0},
                           {1.0, -2.0, 0.5, 0.0, 0.2, 0.7}};
  for (const auto& q : qs) {
    double T[4][4];
    dhForward(q, T);
    const RigidPose p = w.toolPoseAt(q);
    for (int r = 0; r < 3; ++r) {
      // TCP = flange + 0.15 m along flange z.
      EXPECT_NEAR(p.position_m[r], T[r][3] + ur5::kTcpOffsetZ_m * T[r][2], 1e-9);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(p.rotation[r][c], T[r][c], 1e-9);
    }
  }
}

// The object area of the issue, x in [-0.65, -0.30], y in [-0.30, 0.20], is reachable with
// the tool pointing straight down at every height from 2 cm to 30 cm above the table.
TEST(WorldArm, ToolDownReachCoversTheObjectArea) {
  SimWorld w;
  int solved = 0;
  for (double z : {0.02, 0.15, 0.30})
    for (double x = -0.65; x <= -0.30 + 1e-9; x += 0.05)
      for (double y = -0.30; y <= 0.20 + 1e-9; y += 0.05) {
        double q[6];
        ASSERT_TRUE(posture::solveToolDown(w, x, y, z, q)) << x << " " << y << " " << z;
        const RigidPose p = w.toolPoseAt(q);
        EXPECT_NEAR(p.rotation[2][2], -1.0, 1e-9);
        ++solved;
      }
  EXPECT_EQ(solved, 3 * 8 * 11);
  // Horizontal reach (distance of the TCP from the base axis) at grasp height, by bisection:
  // reported in docs/sim.md.
  double lo = 0.3, hi = 1.2, q[6];
  for (int i = 0; i < 30; ++i) {
    const double r = (lo + hi) / 2;
    (posture::solveToolDown(w, -r, 0.0, 0.035, q) ? lo : hi) = r;
  }
  std::printf("tool-down reach at z = 0.035 m: %.3f m from the base axis\n", lo);
  EXPECT_GT(lo, std::hypot(0.65, 0.30));
  EXPECT_FALSE(posture::solveToolDown(w, -1.2, 0.0, 0.035, q));  // out of reach
}

// Simbody's gravity torques equal the textbook sum over the DH chain built from
// ur5_parameters.h alone (what a firmware model computes): tau_i = -z_{i-1} . sum_j
// (c_j - o_{i-1}) x m_j g, with the gripper's palm (0.9 kg at z 0.06) and both jaws
// (2 x 0.1 kg at z 0.15, symmetric) on the flange.
TEST(WorldArm, GravityTorquesMatchTheParameterModel) {
  SimWorld w;
  const double qs[3][6] = {{0, -1.571, 1.571, -1.571, -1.571, 0},
                           {0.4, -0.7, 1.1, -2.0, 0.6, 1.0},
                           {-1.2, -2.2, -0.8, 0.3, -1.3, -0.5}};
  for (const auto& q : qs) {
    // Frames 0..6: origin o and z axis of each, and every mass with its centre in base frame.
    double T[7][4][4];
    double o[7][3], z[7][3];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T[0][r][c] = r == c;
    for (int i = 0; i < 6; ++i) {
      double qi[6] = {0, 0, 0, 0, 0, 0};
      for (int k = 0; k <= i; ++k) qi[k] = q[k];
      // dhForward over the first i+1 joints: zero the rest and undo their constant part by
      // recomputing the product directly.
      double A[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
      for (int k = 0; k <= i; ++k) {
        const double ct = std::cos(qi[k]), st = std::sin(qi[k]);
        const double ca = std::cos(ur5::kDhAlpha_rad[k]), sa = std::sin(ur5::kDhAlpha_rad[k]);
        const double Ti[4][4] = {{ct, -st * ca, st * sa, ur5::kDhA_m[k] * ct},
                                 {st, ct * ca, -ct * sa, ur5::kDhA_m[k] * st},
                                 {0, sa, ca, ur5::kDhD_m[k]},
                                 {0, 0, 0, 1}};
        double R[4][4];
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) {
            R[r][c] = 0;
            for (int m = 0; m < 4; ++m) R[r][c] += A[r][m] * Ti[m][c];
          }
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) A[r][c] = R[r][c];
      }
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) T[i + 1][r][c] = A[r][c];
    }
    for (int i = 0; i < 7; ++i)
      for (int r = 0; r < 3; ++r) {
        o[i][r] = T[i][r][3];
        z[i][r] = T[i][r][2];
      }
    struct Mass { int frame; double m; double c[3]; };
    std::vector<Mass> masses;
    for (int j = 0; j < 6; ++j)
      masses.push_back({j + 1, ur5::kLinkMass_kg[j],
                        {ur5::kLinkCom_m[j][0], ur5::kLinkCom_m[j][1], ur5::kLinkCom_m[j][2]}});
    masses.push_back({6, ur5::kGripperMass_kg, {0, 0, ur5::kGripperCom_m[2]}});
    masses.push_back({6, 2 * ur5::kJawMass_kg, {0, 0, ur5::kPadCenterZ_m}});
    double expected[6] = {0, 0, 0, 0, 0, 0};
    for (const Mass& ms : masses) {
      double c[3];
      for (int r = 0; r < 3; ++r)
        c[r] = T[ms.frame][r][0] * ms.c[0] + T[ms.frame][r][1] * ms.c[1] +
               T[ms.frame][r][2] * ms.c[2] + T[ms.frame][r][3];
      const double F[3] = {0, 0, -9.81 * ms.m};
      for (int i = 0; i < ms.frame; ++i) {  // joint i+1 turns about z_i through o_i
        const double d[3] = {c[0] - o[i][0], c[1] - o[i][1], c[2] - o[i][2]};
        const double moment[3] = {d[1] * F[2] - d[2] * F[1], d[2] * F[0] - d[0] * F[2],
                                  d[0] * F[1] - d[1] * F[0]};
        expected[i] -= z[i][0] * moment[0] + z[i][1] * moment[1] + z[i][2] * moment[2];
      }
    }
    double tau[6];
    w.gravityTorques(q, tau);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(tau[i], expected[i], 1e-6) << "joint " << i + 1;
  }
}

TEST(WorldArm, GravityTorquesHoldTheArmStill) {
  SimWorld w;
  double q0[6], tau[6];
  w.jointPositions(q0);
  for (int k = 0; k < 500; ++k) {
    double q[6];
    w.jointPositions(q);
    w.gravityTorques(q, tau);
    w.setJointTorques(tau);
    w.step();
  }
  EXPECT_EQ(w.time_us(), 500000u);
  double q[6];
  w.jointPositions(q);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(q[i], q0[i], 1e-3) << "joint " << i;
  // The shoulder carries the arm stretched out horizontally: tens of N m, not zero.
  w.gravityTorques(q0, tau);
  EXPECT_GT(std::abs(tau[1]), 10.0);
}

TEST(WorldArm, ArmFallsUnderGravityWithoutTorque) {
  SimWorld w;
  double q0[6];
  w.jointPositions(q0);
  for (int k = 0; k < 300; ++k) w.step();
  EXPECT_EQ(w.time_us(), 300000u);
  EXPECT_EQ(w.integratorSteps(), 300u * 4u);  // 1 ms period, 0.25 ms fixed step
  double q[6];
  w.jointPositions(q);
  EXPECT_GT(std::abs(q[1] - q0[1]), 0.05);  // the shoulder drops
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(std::isfinite(q[i]));
}

TEST(WorldArm, TorquesAreSaturatedAtTheLimits) {
  SimWorld w;
  // 1000 N m on the wrist would spin it far faster than 28 N m can within 10 ms.
  double tau[6] = {0, 0, 0, 0, 0, 1000};
  double q[6];
  w.jointPositions(q);
  double g[6];
  w.gravityTorques(q, g);
  for (int i = 0; i < 5; ++i) tau[i] = g[i];
  SimWorld ref;
  double tau_ref[6];
  for (int i = 0; i < 6; ++i) tau_ref[i] = tau[i];
  tau_ref[5] = ur5::kTorqueMax_nm[5];
  w.setJointTorques(tau);
  ref.setJointTorques(tau_ref);
  for (int k = 0; k < 10; ++k) {
    w.step();
    ref.step();
  }
  double u[6], u_ref[6];
  w.jointVelocities(u);
  ref.jointVelocities(u_ref);
  EXPECT_GT(u[5], 0.5);
  EXPECT_NEAR(u[5], u_ref[5], 1e-9);
}

TEST(WorldGripper, OpensAndClosesWithinItsRange) {
  SimWorld w;
  EXPECT_NEAR(w.gripperWidth_m(), ur5::kWidthMax_m, 1e-6);
  w.setGripperForce(-30);
  for (int k = 0; k < 400; ++k) {
    double q[6], g[6];
    w.jointPositions(q);
    w.gravityTorques(q, g);
    w.setJointTorques(g);
    w.step();
  }
  EXPECT_NEAR(w.gripperWidth_m(), 0.0, 1e-3);  // closed on nothing: on the end stop
  EXPECT_NEAR(w.gripperSqueezeForce_n(), 0.0, 1e-9);
  w.setGripperForce(500);  // saturates at +100 N
  for (int k = 0; k < 400; ++k) w.step();
  EXPECT_NEAR(w.gripperWidth_m(), ur5::kWidthMax_m, 2e-3);
}

TEST(WorldObjects, BoxesAndCylinderRestOnTheTable) {
  SimWorld w;
  Scene s = defaultScene();
  *s.add_objects() = box("a", -0.5, -0.2, 0.05, 0.05, 0.08, 0.2);
  *s.add_objects() = box("b", -0.4, 0.1, 0.06, 0.04, 0.04, 0.1);
  SceneObject c = box("c", -0.6, 0.05, 0.05, 0, 0.1, 0.3);
  c.set_shape(SceneObject::SHAPE_CYLINDER);
  *s.add_objects() = c;
  w.loadScene(s);
  std::vector<ObjectPose> half_way;
  for (int k = 0; k < 1000; ++k) {
    double q[6], g[6];
    w.jointPositions(q);
    w.gravityTorques(q, g);
    w.setJointTorques(g);
    w.step();
    if (k == 499) half_way = w.objectPoses();
  }
  EXPECT_EQ(w.time_us(), 1000000u);
  const auto poses = w.objectPoses();
  ASSERT_EQ(half_way.size(), 3u);
  for (int i = 0; i < 3; ++i) {  // at rest: no creep in the second half second
    EXPECT_NEAR(poses[i].pose().position_m().x(), half_way[i].pose().position_m().x(), 1e-6);
    EXPECT_NEAR(poses[i].pose().position_m().y(), half_way[i].pose().position_m().y(), 1e-6);
    EXPECT_NEAR(poses[i].pose().position_m().z(), half_way[i].pose().position_m().z(), 1e-6);
  }
  ASSERT_EQ(poses.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const auto& p = poses[i].pose();
    const auto& o = s.objects(i);
    EXPECT_EQ(poses[i].name(), o.name());
    EXPECT_NEAR(p.position_m().x(), o.pose().position_m().x(), 1e-4) << o.name();
    EXPECT_NEAR(p.position_m().y(), o.pose().position_m().y(), 1e-4) << o.name();
    EXPECT_NEAR(p.position_m().z(), o.size_m().z() / 2, 3e-4) << o.name();
    EXPECT_NEAR(std::abs(p.qw()), 1.0, 1e-5) << o.name();
  }
}

TEST(WorldObjects, DroppedBoxLandsAndStacks) {
  SimWorld w;
  Scene s = defaultScene();
  *s.add_objects() = box("base", -0.5, 0.0, 0.1, 0.1, 0.05, 0.5);
  SceneObject top = box("top", -0.5, 0.0, 0.04, 0.04, 0.04, 0.1);
  top.mutable_pose()->mutable_position_m()->set_z(0.05 + 0.02 + 0.03);  // 3 cm above
  *s.add_objects() = top;
  w.loadScene(s);
  for (int k = 0; k < 1000; ++k) w.step();
  const RigidPose p = w.objectPose("top");
  EXPECT_NEAR(p.position_m[2], 0.07, 5e-4);
  EXPECT_NEAR(p.position_m[0], -0.5, 2e-3);
}

// A hand carries a box kinematically: set before every step it is where it was set (within
// one step's free motion), moving as set; once no longer set it falls and settles physically.
TEST(WorldObjects, SetObjectPoseCarriesAnObjectThatThenFallsAndSettles) {
  SimWorld w;
  Scene s = defaultScene();
  *s.add_objects() = box("a", -0.5, 0.0, 0.05, 0.05, 0.05, 0.2);
  *s.add_objects() = box("b", -0.3, 0.2, 0.05, 0.05, 0.05, 0.2);
  w.loadScene(s);
  const double v[3] = {0.0, 0.2, 0.0}, still[3] = {0, 0, 0};
  const double yaw_rate = 0.5;  // rad/s about z
  const double omega[3] = {0, 0, yaw_rate};
  RigidPose set{};
  for (int k = 0; k < 500; ++k) {
    const double t = k * 1e-3;
    const double yaw = yaw_rate * t;
    set = RigidPose{{-0.5, v[1] * t, 0.10}, {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}, {}};
    w.setObjectPose("a", set, v, omega);
    const RigidPose now = w.objectPose("a");
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(now.position_m[i], set.position_m[i], 1e-9);
    w.step();
  }
  // One step later it moved on as set (gravity pulled it down by g dt^2 / 2 only).
  RigidPose after = w.objectPose("a");
  EXPECT_NEAR(after.position_m[1], set.position_m[1] + v[1] * 1e-3, 1e-6);
  EXPECT_NEAR(after.position_m[2], 0.10, 1e-5);
  EXPECT_NEAR(2 * std::atan2(after.quaternion[3], after.quaternion[0]), yaw_rate * 0.5, 1e-4);
  // Put down 0.3 mm above the table at rest, then left to physics: it settles there.
  const RigidPose down{{-0.5, 0.1, 0.025 + 0.0003}, {1, 0, 0, 0}, {}};
  w.setObjectPose("a", down, still, still);
  for (int k = 0; k < 1000; ++k) w.step();
  after = w.objectPose("a");
  EXPECT_NEAR(after.position_m[0], -0.5, 1e-4);
  EXPECT_NEAR(after.position_m[1], 0.1, 1e-4);
  EXPECT_NEAR(after.position_m[2], 0.025, 3e-4);
  EXPECT_NEAR(after.quaternion[0], 1.0, 1e-6);
  // Dropped from 5 cm it falls: physics, not the last pose set.
  const RigidPose high{{-0.5, 0.1, 0.075}, {1, 0, 0, 0}, {}};
  w.setObjectPose("a", high, still, still);
  for (int k = 0; k < 50; ++k) w.step();
  EXPECT_LT(w.objectPose("a").position_m[2], 0.075 - 0.5 * 9.81 * 0.05 * 0.05 + 1e-3);
  for (int k = 0; k < 1000; ++k) w.step();
  EXPECT_NEAR(w.objectPose("a").position_m[2], 0.025, 5e-4);
  // The other object was not touched.
  EXPECT_NEAR(w.objectPose("b").position_m[0], -0.3, 1e-4);
  EXPECT_NEAR(w.objectPose("b").position_m[1], 0.2, 1e-4);
}

TEST(WorldObjects, SetObjectPoseRefusesBadInputAndChangesNothing) {
  SimWorld w;
  Scene s = defaultScene();
  *s.add_objects() = box("a", -0.5, 0.0, 0.05, 0.05, 0.05, 0.2);
  w.loadScene(s);
  const double z[3] = {0, 0, 0}, nan3[3] = {0, std::nan(""), 0};
  const RigidPose ok{{-0.5, 0.0, 0.2}, {1, 0, 0, 0}, {}};
  const RigidPose not_unit{{-0.5, 0.0, 0.2}, {0.5, 0, 0, 0}, {}};
  EXPECT_THROW(w.setObjectPose("nothing", ok, z, z), Error);
  EXPECT_THROW(w.setObjectPose("a", not_unit, z, z), Error);
  EXPECT_THROW(w.setObjectPose("a", ok, nan3, z), Error);
  EXPECT_NEAR(w.objectPose("a").position_m[2], 0.025, 1e-6);
}

TEST(WorldScene, ExampleSceneFileLoadsAndSettles) {
  Scene s;
  readJsonFile(std::string(APPRENTICE_SOURCE_DIR) + "/sim/robot/scenes/tabletop.json", s);
  SimWorld w;
  w.loadScene(s);
  EXPECT_EQ(w.scene().name(), "tabletop");
  ASSERT_EQ(w.objectPoses().size(), 3u);
  EXPECT_EQ(w.scene().initial_joints_rad_size(), 6);  // home filled in
  EXPECT_DOUBLE_EQ(w.scene().objects(1).friction(), 0.8);  // default filled in
  for (int k = 0; k < 200; ++k) w.step();
  EXPECT_NEAR(w.objectPose("can").position_m[2], 0.06, 2e-4);
}

TEST(WorldScene, RejectsBadScenes) {
  SimWorld w;
  auto expectError = [&](const Scene& s, const std::string& fragment) {
    try {
      w.loadScene(s);
      FAIL() << "accepted a scene that should fail with " << fragment;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  Scene base = defaultScene();
  *base.add_objects() = box("a", -0.5, 0, 0.05, 0.05, 0.05, 0.1);
  w.loadScene(base);
  Scene s = base;
  *s.add_objects() = box("a", -0.3, 0, 0.05, 0.05, 0.05, 0.1);
  expectError(s, "not unique");
  s = base;
  s.mutable_objects(0)->mutable_size_m()->set_y(0);
  expectError(s, "positive");
  s = base;
  s.mutable_objects(0)->set_mass_kg(-1);
  expectError(s, "mass_kg");
  s = base;
  s.mutable_objects(0)->mutable_pose()->set_qx(0.5);
  expectError(s, "unit quaternion");
  s = base;
  s.mutable_objects(0)->mutable_pose()->mutable_position_m()->set_z(0.01);
  expectError(s, "inside the table");
  s = base;
  *s.add_objects() = box("b", -0.47, 0.01, 0.05, 0.05, 0.05, 0.1);
  expectError(s, "interpenetrate");
  s = base;
  s.add_initial_joints_rad(0.0);
  expectError(s, "initial_joints_rad");
  s = base;
  for (int i = 0; i < 6; ++i) s.add_initial_joints_rad(i == 2 ? 4.0 : 0.0);
  expectError(s, "joint limit");
  s = base;
  s.mutable_objects(0)->set_name("");
  expectError(s, "name is empty");
  // The failed loads kept the previous world; reset() reloads it.
  for (int k = 0; k < 10; ++k) w.step();
  EXPECT_EQ(w.time_us(), 10000u);
  w.reset();
  EXPECT_EQ(w.time_us(), 0u);
  w.step();
  EXPECT_EQ(w.time_us(), 1000u);
  EXPECT_EQ(w.objectPoses().size(), 1u);
  EXPECT_THROW(w.objectPose("nope"), Error);
  // Touching is fine: two boxes side by side, exactly in contact.
  s = base;
  *s.add_objects() = box("b", -0.45, 0, 0.05, 0.05, 0.05, 0.1);
  EXPECT_NO_THROW(w.loadScene(s));
}

}  // namespace
}  // namespace apprentice::sim
