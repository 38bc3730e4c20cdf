// The whole grasp: a box placed between the open jaws (at the world's own TCP pose) is
// squeezed with 40 N, lifted 10 cm, carried sideways, put down and released. A test-local
// joint PD with Simbody's gravity compensation drives the arm.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "sim/robot/sim_world.h"
#include "tests/sim/test_postures.h"

namespace apprentice::sim {
namespace {

using posture::solveXZ;
constexpr double kPi = 3.14159265358979323846;

// Box position in the tool frame.
void inToolFrame(const RigidPose& tool, const RigidPose& obj, double out[3]) {
  for (int c = 0; c < 3; ++c) {
    out[c] = 0;
    for (int r = 0; r < 3; ++r)
      out[c] += tool.rotation[r][c] * (obj.position_m[r] - tool.position_m[r]);
  }
}

struct Phase {
  double t_end_s;
  const double* q_to;  // joint target reached at t_end (min-jerk from the previous one)
  double grip_n;
};

class Grasp : public ::testing::TestWithParam<SceneObject::Shape> {};

TEST_P(Grasp, ObjectIsPickedCarriedAndPutDownStanding) {
  const SceneObject::Shape shape = GetParam();
  SimWorld w;
  // The TCP (pad centre) 1 cm above the object's centre, so the 7 cm object's top stays
  // 5 mm clear of the palm (pads span 2 cm either side of the TCP, the palm starts 3 cm up).
  const double x = -0.45, box_h = 0.07, z_grasp = box_h / 2 + 0.01;
  double q_grasp[6], q_lift[6], q_carry[6], q_down[6];
  solveXZ(w, x, z_grasp, q_grasp);
  solveXZ(w, x, z_grasp + 0.10, q_lift);
  const double swing_rad = 0.4;  // carry sideways about the base axis
  for (int i = 0; i < 6; ++i) {
    q_carry[i] = q_lift[i];
    q_down[i] = q_grasp[i];
  }
  q_carry[0] += swing_rad;
  q_down[0] += swing_rad;

  const RigidPose tcp = w.toolPoseAt(q_grasp);
  ASSERT_NEAR(tcp.position_m[2], z_grasp, 1e-6);
  ASSERT_NEAR(tcp.rotation[2][2], -1.0, 1e-6);  // tool z straight down
  Scene scene = defaultScene();
  for (double q : q_grasp) scene.add_initial_joints_rad(q);
  SceneObject& box = *scene.add_objects();
  box.set_name("box");
  box.set_shape(shape);
  box.mutable_size_m()->set_x(0.05);
  box.mutable_size_m()->set_y(shape == SceneObject::SHAPE_BOX ? 0.05 : 0.0);
  box.mutable_size_m()->set_z(box_h);
  box.set_mass_kg(0.2);
  // Box centre at the TCP, faces square to the jaws (flange y = tool y).
  const double yaw = std::atan2(tcp.rotation[1][1], tcp.rotation[0][1]);
  box.mutable_pose()->mutable_position_m()->set_x(tcp.position_m[0]);
  box.mutable_pose()->mutable_position_m()->set_y(tcp.position_m[1]);
  box.mutable_pose()->mutable_position_m()->set_z(box_h / 2);
  box.mutable_pose()->set_qw(std::cos(yaw / 2));
  box.mutable_pose()->set_qz(std::sin(yaw / 2));
  w.loadScene(scene);

  const Phase phases[] = {{0.3, q_grasp, 20},  {1.0, q_grasp, -40}, {2.5, q_lift, -40},
                          {4.0, q_carry, -40}, {5.5, q_down, -40},  {6.0, q_down, 40},
                          {6.8, q_carry, 40}};
  const double kp[6] = {600, 600, 400, 60, 60, 20}, kd[6] = {40, 40, 25, 3, 3, 1};
  double q_from[6];
  for (int i = 0; i < 6; ++i) q_from[i] = q_grasp[i];
  double t_start = 0, held_ref[3] = {0, 0, 0}, max_dev_m = 0, max_lift_z = 0;
  double squeeze_n = 0, width_m = 0;
  for (const Phase& ph : phases) {
    while (w.time_us() * 1e-6 < ph.t_end_s - 1e-9) {
      const double t = w.time_us() * 1e-6;
      double s = (t - t_start) / (ph.t_end_s - t_start);
      s = s * s * s * (10 - 15 * s + 6 * s * s);  // minimum jerk
      double q[6], u[6], g[6], tau[6];
      w.jointPositions(q);
      w.jointVelocities(u);
      w.gravityTorques(q, g);
      for (int i = 0; i < 6; ++i) {
        const double q_ref = q_from[i] + s * (ph.q_to[i] - q_from[i]);
        tau[i] = kp[i] * (q_ref - q[i]) - kd[i] * u[i] + g[i];
      }
      w.setJointTorques(tau);
      w.setGripperForce(ph.grip_n);
      w.step();
      const double now = w.time_us() * 1e-6;
      double rel[3];
      inToolFrame(w.toolPose(), w.objectPose("box"), rel);
      if (std::abs(now - 1.0) < 1e-9) {  // squeezed: the reference grip
        for (int k = 0; k < 3; ++k) held_ref[k] = rel[k];
        squeeze_n = w.gripperSqueezeForce_n();
        width_m = w.gripperWidth_m();
      }
      if (now > 1.0 && now <= 5.5) {
        const double dev = std::sqrt(std::pow(rel[0] - held_ref[0], 2) +
                                     std::pow(rel[1] - held_ref[1], 2) +
                                     std::pow(rel[2] - held_ref[2], 2));
        max_dev_m = std::max(max_dev_m, dev);
        max_lift_z = std::max(max_lift_z, w.objectPose("box").position_m[2]);
      }
    }
    for (int i = 0; i < 6; ++i) q_from[i] = ph.q_to[i];
    t_start = ph.t_end_s;
  }
  const RigidPose end_pose = w.objectPose("box");
  std::printf("squeeze %.2f N, width %.4f m, max slip %.3f mm, max lift z %.4f m, end z %.5f m, "
              "upright cos %.6f\n", squeeze_n, width_m, max_dev_m * 1000, max_lift_z,
              end_pose.position_m[2], end_pose.rotation[2][2]);
  EXPECT_NEAR(squeeze_n, 40.0, 4.0);
  // The compliant pads sink into the object at 40 N: ~0.5 mm each on a box face, ~1.5 mm on
  // a cylinder (a line contact loads fewer probes).
  EXPECT_NEAR(width_m, 0.05, shape == SceneObject::SHAPE_BOX ? 1.5e-3 : 3.5e-3);
  EXPECT_LT(max_dev_m, 0.005) << "the box slipped in the fingers";
  EXPECT_GT(max_lift_z, box_h / 2 + 0.095) << "the box was not lifted";
  // Put down where the TCP went, standing upright on the table, the gripper gone.
  const RigidPose end = w.objectPose("box");
  const RigidPose down = w.toolPoseAt(q_down);
  EXPECT_NEAR(end.position_m[0], down.position_m[0], 0.005);
  EXPECT_NEAR(end.position_m[1], down.position_m[1], 0.005);
  EXPECT_NEAR(end.position_m[2], box_h / 2, 0.002);
  EXPECT_GT(end.rotation[2][2], std::cos(3.0 * kPi / 180));  // upright within 3 degrees
  EXPECT_GT(w.toolPose().position_m[2], 0.12);               // the gripper retreated
  // The carry really moved it sideways.
  EXPECT_GT(std::hypot(end.position_m[0] - tcp.position_m[0],
                       end.position_m[1] - tcp.position_m[1]), 0.15);
}

INSTANTIATE_TEST_SUITE_P(BoxAndCylinder, Grasp,
                         ::testing::Values(SceneObject::SHAPE_BOX, SceneObject::SHAPE_CYLINDER));

}  // namespace
}  // namespace apprentice::sim
