// The person's input without a window: key bindings, pixels to table points, the pointer,
// wheel and keys moving the hand's target inside the workspace, and the hand following it.
#include "host/teleop/hand_input.h"

#include <gtest/gtest.h>

#include "host/teleop/teleop_view.h"
#include "tests/common/expect_error.h"
#include "tests/teleop/test_camera.h"

namespace apprentice::teleop {
namespace {

using test::followingCamera;

const Eigen::Vector3d kTool(0.40, -0.20, 0.10);  // the following path's start
const Eigen::Vector3d kHand(-0.45, 0.05, 0.25);  // the glove's hand, another frame's numbers

cv::Point2d pixelOf(const vision::CalibratedCamera& c, const Eigen::Vector3d& p) {
  const auto px = projectToImage(c, {p});
  EXPECT_TRUE(px[0].has_value());
  return px[0].value_or(cv::Point2d());
}

TEST(TeleopKeys, BindingsOfQtAndGtkKeyCodes) {
  EXPECT_EQ(keyAction('w'), KeyAction::kUp);
  EXPECT_EQ(keyAction(0x01000016), KeyAction::kUp);  // Qt PageUp
  EXPECT_EQ(keyAction(0xff55), KeyAction::kUp);      // GTK PageUp
  EXPECT_EQ(keyAction('s'), KeyAction::kDown);
  EXPECT_EQ(keyAction(0x01000017), KeyAction::kDown);
  EXPECT_EQ(keyAction(0xff56), KeyAction::kDown);
  EXPECT_EQ(keyAction(' '), KeyAction::kToggleHand);
  EXPECT_EQ(keyAction('q'), KeyAction::kQuit);
  EXPECT_EQ(keyAction(27), KeyAction::kQuit);
  EXPECT_EQ(keyAction('x'), KeyAction::kNone);
  EXPECT_EQ(keyAction(-1), KeyAction::kNone);  // waitKey's "no key"
}

TEST(TeleopPixelOnPlane, InvertsTheProjectionAtTheGivenHeight) {
  for (double k1 : {0.0, -0.2}) {
    const auto cam = followingCamera(k1);
    for (const Eigen::Vector3d& p : {kTool, Eigen::Vector3d(0.62, 0.08, 0.28), Eigen::Vector3d(0.5, -0.1, 0.0)}) {
      const auto back = pixelOnPlane(cam, pixelOf(cam, p), p.z());
      ASSERT_TRUE(back.has_value());
      EXPECT_LT((*back - p).norm(), 1e-6) << "k1 " << k1;
    }
  }
}

TEST(TeleopPixelOnPlane, NoPointAboveTheCameraAndUnlocatedCamerasRefused) {
  const auto cam = followingCamera();
  // The camera looks down: a plane above it is met behind it.
  EXPECT_FALSE(pixelOnPlane(cam, {320, 240}, cam.base_from_camera->translation().z() + 1.0).has_value());
  vision::CalibratedCamera unlocated = cam;
  unlocated.base_from_camera.reset();
  apprentice::test::expectErrorNaming([&] { pixelOnPlane(unlocated, {320, 240}, 0.1); }, "no pose in the base frame");
}

TEST(TeleopHandInput, ThePointerMovesTheTargetUnderThePointerAtItsHeight) {
  const auto cam = followingCamera();
  HandInput in(cam, fixture::WorkspaceBox{}, kTool, kHand);
  const cv::Point2d at_tool = pixelOf(cam, kTool);
  in.pointerAt(at_tool + cv::Point2d(40, 0));  // the first position only sets the reference
  EXPECT_LT((in.target_m() - kTool).norm(), 1e-12);
  in.pointerAt(at_tool);
  const Eigen::Vector3d want_back = kTool - (*pixelOnPlane(cam, at_tool + cv::Point2d(40, 0), kTool.z()) - kTool);
  EXPECT_LT((in.target_m() - want_back).norm(), 1e-9);
  // Right in the image is +x of the base for the camera over the path, up is +y; the height stays.
  const Eigen::Vector3d before = in.target_m();
  in.pointerAt(at_tool + cv::Point2d(100, 0));
  const Eigen::Vector3d right = in.target_m() - before;
  EXPECT_GT(right.x(), 0.05);
  EXPECT_LT(std::abs(right.y()), 0.2 * right.x());
  EXPECT_NEAR(right.z(), 0.0, 1e-12);
  const Eigen::Vector3d mid = in.target_m();
  in.pointerAt(at_tool + cv::Point2d(100, -80));
  EXPECT_GT((in.target_m() - mid).y(), 0.04);
  // The pointer leaving the image: coming back elsewhere moves nothing.
  in.pointerLeft();
  const Eigen::Vector3d held = in.target_m();
  in.pointerAt({10, 10});
  EXPECT_LT((in.target_m() - held).norm(), 1e-12);
}

TEST(TeleopHandInput, WheelAndKeysMoveUpAndDownAndTheHandClosesAndQuits) {
  HandInput in(followingCamera(), fixture::WorkspaceBox{}, kTool, kHand);
  in.wheel(2);
  EXPECT_NEAR(in.target_m().z(), kTool.z() + 0.02, 1e-12);
  EXPECT_EQ(in.key('s'), KeyAction::kDown);
  EXPECT_EQ(in.key(0x01000017), KeyAction::kDown);
  EXPECT_EQ(in.key('w'), KeyAction::kUp);
  EXPECT_NEAR(in.target_m().z(), kTool.z() + 0.01, 1e-12);
  EXPECT_FALSE(in.closed());
  const auto open = in.sensors_m();
  in.key(' ');
  EXPECT_TRUE(in.closed());
  const auto closed = in.sensors_m();
  EXPECT_LT((open[0] - closed[0]).norm(), 1e-12);  // the back of the hand stays
  for (int f = 1; f < 4; ++f) EXPECT_LT((closed[f] - closed[0]).norm(), (open[f] - open[0]).norm());
  in.key(' ');
  in.key(' ');
  EXPECT_EQ(in.closures(), 2);
  EXPECT_FALSE(in.quit());
  in.key(27);
  EXPECT_TRUE(in.quit());
}

TEST(TeleopHandInput, TheHandFollowsItsTargetAtABoundedSpeed) {
  HandInputOptions o;
  o.hand_speed_m_s = 0.25;
  HandInput in(followingCamera(), fixture::WorkspaceBox{}, kTool, kHand, o);
  for (int i = 0; i < 10; ++i) in.key('w');  // 0.10 m up
  EXPECT_LT((in.hand_m() - kHand).norm(), 1e-12);  // not moved before it advances
  in.advance(0.2);
  EXPECT_NEAR((in.hand_m() - kHand).z(), 0.05, 1e-12);
  in.advance(0.2);
  EXPECT_LT((in.followed_m() - in.target_m()).norm(), 1e-12);
  // The back of the hand moved exactly as the target did: the tool is asked to go there.
  EXPECT_LT((in.sensors_m()[0] - (kHand + (in.target_m() - kTool))).norm(), 1e-12);
}

TEST(TeleopHandInput, TheTargetStaysInsideTheWorkspaceAndAboveTheTable) {
  fixture::WorkspaceBox ws;
  ws.min_m = {0.3, -0.3, 0.005};
  ws.max_m = {0.7, 0.2, 0.5};
  HandInput in(followingCamera(), ws, kTool, kHand);
  for (int i = 0; i < 30; ++i) in.key('s');
  EXPECT_NEAR(in.target_m().z(), 0.03, 1e-12);  // min_height_m, above ws.z_min + margin
  in.wheel(100);
  EXPECT_NEAR(in.target_m().z(), 0.49, 1e-12);  // ws.z_max - margin
  const auto cam = followingCamera();
  in.pointerAt(pixelOf(cam, kTool));
  in.pointerAt(pixelOf(cam, kTool) + cv::Point2d(600, 0));
  EXPECT_NEAR(in.target_m().x(), 0.69, 1e-12);
}

TEST(TeleopHandInput, RefusesWhatItCannotWorkWith) {
  using apprentice::test::expectErrorNaming;
  auto cam = followingCamera();
  fixture::WorkspaceBox ws;
  ws.max_m.x() = 0.3;
  expectErrorNaming([&] { HandInput(cam, ws, kTool, kHand); }, "outside the workspace");
  HandInputOptions o;
  o.key_step_m = 0;
  expectErrorNaming([&] { HandInput(cam, {}, kTool, kHand, o); }, "steps");
  o = {};
  o.hand_speed_m_s = NAN;
  expectErrorNaming([&] { HandInput(cam, {}, kTool, kHand, o); }, "speed");
  expectErrorNaming([&] { HandInput(cam, {}, Eigen::Vector3d(NAN, 0, 0), kHand); }, "not finite");
  cam.base_from_camera.reset();
  expectErrorNaming([&] { HandInput(cam, {}, kTool, kHand); }, "no pose in the base frame");
}

}  // namespace
}  // namespace apprentice::teleop
