// The simulated person demonstrating a task on the board (sim/person): a two-move script run
// in process through the sim endpoint moves the objects to the scripted poses, where they stay;
// the glove sees the hand close and open; the scene camera sees the hand; bad scripts are
// refused with the reason and change nothing.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "tests/hil/sim_harness.h"
#include "tests/sim/test_objects.h"

namespace apprentice::hil {
namespace {

constexpr double kDeg = M_PI / 180.0;

sim::Scene demonstrationScene() {
  using sim::SceneObject;
  sim::Scene s = sim::defaultScene();
  *s.add_objects() = sim::testing::restingObject("box", SceneObject::SHAPE_BOX, -0.50, -0.30, 0.05, 0.05, 0.07, 0.2);
  *s.add_objects() = sim::testing::restingObject("block", SceneObject::SHAPE_BOX, -0.55, 0.15, 0.06, 0.06, 0.06, 0.3);
  *s.add_objects() = sim::testing::restingObject("can", SceneObject::SHAPE_CYLINDER, -0.40, 0.15, 0.066, 0, 0.12, 0.35);
  return s;
}

sim::DemonstrationMove move(const std::string& object, double x, double y, double theta_deg,
                            const std::string& grasp = "") {
  sim::DemonstrationMove m;
  m.set_object(object);
  m.set_x(x);
  m.set_y(y);
  m.set_theta_deg(theta_deg);
  m.set_grasp(grasp);
  return m;
}

sim::SimRequest startRequest(std::initializer_list<sim::DemonstrationMove> moves, uint64_t seed = 3) {
  sim::SimRequest req;
  req.set_id(1);
  for (const auto& m : moves) *req.mutable_start_demonstration()->add_moves() = m;
  req.mutable_start_demonstration()->set_seed(seed);
  return req;
}

sim::SimResponse getStatus(SimHarness& h) {
  sim::SimRequest req;
  req.set_get_demonstration(true);
  return h.board.handle(req);
}

double yawOf(const sim::RigidPose& p) { return std::atan2(p.rotation[1][0], p.rotation[0][0]); }

double thumbIndexAperture(const sim::SimGlove& g) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = g.lastTruePose(1).position_m[k] - g.lastTruePose(2).position_m[k];
    d2 += d * d;
  }
  return std::sqrt(d2);
}

// Pixels whose grey level differs by more than 40 (well above the camera's noise).
int changedPixels(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  int n = 0;
  for (int r = 0; r < diff.rows; ++r)
    for (int c = 0; c < diff.cols; ++c) {
      const cv::Vec3b v = diff.at<cv::Vec3b>(r, c);
      if ((v[0] + v[1] + v[2]) / 3 > 40) ++n;
    }
  return n;
}

TEST(Demonstration, TwoMovesPutTheObjectsWhereTheScriptSaysAndTheyStay) {
  SimHarness h(demonstrationScene());
  h.hello();
  const sim::RigidPose block_before = h.world.objectPose("block");
  sim::SimResponse r = h.board.handle(startRequest({move("box", -0.65, -0.15, 30), move("can", -0.55, 0.0, -45)}));
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.demonstration().active());
  EXPECT_EQ(r.demonstration().moves(), 2u);
  const sim::DemonstratingPerson& person = *h.board.activeDemonstration();
  EXPECT_EQ(person.grasp(0), "three_finger_thumb");  // a small box: the fingertips
  EXPECT_EQ(person.grasp(1), "large_diameter");      // a 66 mm can: wrapped
  const double end_s = person.endTime_s();
  for (size_t m = 0; m < 2; ++m)
    std::printf("move %zu: starts %.2f s, hand closed %.2f s, release %.2f s; demonstration ends %.2f s\n", m + 1,
                person.moveStartTime_s(m), person.graspClosedTime_s(m), person.releaseTime_s(m), end_s);
  EXPECT_GT(end_s, 2 * 4.0);
  EXPECT_LT(end_s, 2 * 8.0);

  // Glove apertures while the hand holds an object and while it is open above the table.
  double held_max[2] = {0, 0}, open_min[2] = {1, 1};
  bool camera_checked = false;
  const int ticks = static_cast<int>(std::ceil(end_s * 1000)) + 20;
  for (int k = 0; k < ticks; ++k) {
    h.tick();
    if (k % 33 != 0) continue;
    const double t = (h.board.clock().micros() - r.demonstration().start_us()) * 1e-6;
    const double aperture = thumbIndexAperture(h.board.glove());
    const int holding = person.holdingAt(t - 0.05);  // the glove samples at 30 Hz
    if (holding >= 0 && person.holdingAt(t) == holding) held_max[holding] = std::max(held_max[holding], aperture);
    // Opened: from the end of the opening to the rise's end.
    for (size_t m = 0; m < 2; ++m)
      if (t > person.releaseTime_s(m) + 0.7 && t < person.releaseTime_s(m) + 1.0)
        open_min[m] = std::min(open_min[m], aperture);
    // Half-way through the first carry the box is in the hand, up in the air, and the scene
    // camera sees the hand over the table.
    if (!camera_checked && t > (person.graspClosedTime_s(0) + person.releaseTime_s(0)) / 2) {
      camera_checked = true;
      EXPECT_GT(h.world.objectPose("box").position_m[2], 0.035 + 0.05);
      const auto parts = h.board.personParts();
      EXPECT_EQ(parts.size(), 7u);  // palm, five fingers, forearm
      const cv::Mat with = h.board.cameras().render("scene", h.world, parts).bgr;
      const cv::Mat without = h.board.cameras().render("scene", h.world).bgr;
      const int changed = changedPixels(with, without);
      EXPECT_GT(changed, 1000) << "the scene camera does not see the hand";
      std::printf("hand pixels in the scene camera: %d\n", changed);
    }
  }
  EXPECT_TRUE(camera_checked);
  for (int m = 0; m < 2; ++m) {
    std::printf("move %d (%s): thumb-index aperture at most %.1f mm while holding, at least %.1f mm opened after the release\n",
                m + 1, person.grasp(m).c_str(), held_max[m] * 1e3, open_min[m] * 1e3);
    EXPECT_GT(held_max[m], 0.0);
    EXPECT_GT(open_min[m], held_max[m] + 0.02) << "move " << m + 1;
  }

  r = getStatus(h);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.demonstration().done());
  EXPECT_FALSE(r.demonstration().active());
  ASSERT_EQ(r.demonstration().completed_size(), 2);
  for (const auto& c : r.demonstration().completed()) {
    EXPECT_GT(c.grasp_closed_us(), r.demonstration().start_us());
    EXPECT_GT(c.released_us(), c.grasp_closed_us() + 1000000);
  }
  EXPECT_GT(r.demonstration().completed(1).grasp_closed_us(), r.demonstration().completed(0).released_us());
  EXPECT_TRUE(h.board.personParts().empty());  // done: the person stepped back

  // Settled where scripted, and put after a further second.
  h.run(300);
  const sim::RigidPose box = h.world.objectPose("box"), can = h.world.objectPose("can");
  h.run(1000);
  struct Expect {
    const char* name;
    double x, y, z, yaw_deg;
    sim::RigidPose settled;
  };
  for (const Expect& e : {Expect{"box", -0.65, -0.15, 0.035, 30, box}, Expect{"can", -0.55, 0.0, 0.06, -45, can}}) {
    const sim::RigidPose p = h.world.objectPose(e.name);
    const double err_mm = std::hypot(p.position_m[0] - e.x, p.position_m[1] - e.y, p.position_m[2] - e.z) * 1e3;
    const double yaw_err_deg = std::remainder(yawOf(p) - e.yaw_deg * kDeg, 2 * M_PI) / kDeg;
    std::printf("%s: placed %.3f mm, %.3f deg from the script\n", e.name, err_mm, yaw_err_deg);
    EXPECT_LT(err_mm, 1.0) << e.name;
    EXPECT_LT(std::abs(yaw_err_deg), 0.5) << e.name;
    EXPECT_GT(p.rotation[2][2], std::cos(0.5 * kDeg)) << e.name << " is not upright";
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.position_m[k], e.settled.position_m[k], 1e-4) << e.name << " moved on";
  }
  const sim::RigidPose block = h.world.objectPose("block");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(block.position_m[k], block_before.position_m[k], 1e-4);
  EXPECT_NEAR(yawOf(block), yawOf(block_before), 1e-3);
}

TEST(Demonstration, BadScriptsAreRefusedWithTheReasonAndChangeNothing) {
  SimHarness h(demonstrationScene());
  h.hello();
  h.run(10);
  // A good demonstration runs; the bad ones must leave it (and the world) as it is.
  sim::SimResponse good = h.board.handle(startRequest({move("box", -0.65, -0.15, 30)}));
  ASSERT_TRUE(good.ok()) << good.error();
  const uint64_t start_us = good.demonstration().start_us();
  h.run(5);
  const auto poses = h.world.objectPoses();
  const double nan = std::nan("");
  struct Bad {
    sim::DemonstrationMove m;
    const char* reason;
  };
  for (const Bad& b : {Bad{move("mug", -0.6, 0, 0), "no object named 'mug'"},
                       Bad{move("box", -0.6, 0.75, 0), "off the table"},
                       Bad{move("box", -0.99, 0.0, 0), "off the table"},
                       Bad{move("box", -0.10, 0.3, 0), "out of the person's reach"},
                       Bad{move("box", nan, 0, 0), "finite"},
                       Bad{move("box", -0.6, 0, 1.0 / 0.0), "finite"},
                       Bad{move("box", -0.6, 0, 0, "pinch"), "unknown grasp type 'pinch'"},
                       Bad{move("box", -0.53, 0.14, 0), "overlaps object 'block'"},
                       Bad{move("box", -0.40, 0.19, 0), "overlaps object 'can'"}}) {
    const sim::SimResponse r = h.board.handle(startRequest({b.m}));
    EXPECT_FALSE(r.ok()) << b.reason;
    EXPECT_NE(r.error().find(b.reason), std::string::npos) << r.error();
  }
  // A second move onto where the first put an object is refused too (the script is checked
  // against the objects where they will be).
  const sim::SimResponse r = h.board.handle(startRequest({move("box", -0.65, -0.15, 0), move("can", -0.66, -0.14, 0)}));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("move 2 (object 'can')"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("overlaps object 'box'"), std::string::npos) << r.error();

  const sim::SimResponse s = getStatus(h);
  EXPECT_TRUE(s.demonstration().active());
  EXPECT_EQ(s.demonstration().start_us(), start_us);
  EXPECT_EQ(s.demonstration().moves(), 1u);
  const auto after = h.world.objectPoses();
  for (size_t i = 0; i < poses.size(); ++i)
    EXPECT_NEAR(after[i].pose().position_m().x(), poses[i].pose().position_m().x(), 1e-5);
}

}  // namespace
}  // namespace apprentice::hil
