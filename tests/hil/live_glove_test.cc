// The live glove input: hand poses streamed over the sim endpoint become the glove's hand
// (with its sensor noise), checked before any is taken, ordered by the sender's time stamps;
// and the firmware teleoperates the Simbody arm from them, the tool tracing the circle the
// sender's hand traces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/firmware/fixture_models.h"
#include "tests/hil/sim_harness.h"
#include "wire/crc32.h"

namespace apprentice::hil {
namespace {

/// A live-glove request with one pose: the back of the hand at p, the fingertips 9-12 cm in
/// front of it, every sensor level (identity orientation).
sim::SimRequest livePose(uint64_t time_us, const Eigen::Vector3d& p) {
  sim::SimRequest r;
  sim::LiveHandPose* pose = r.mutable_live_glove()->add_poses();
  pose->set_time_us(time_us);
  for (double dx : {0.0, 0.09, 0.12, 0.10}) {
    link::Pose* s = pose->add_sensors();
    s->set_x_m(p.x() + dx);
    s->set_y_m(p.y());
    s->set_z_m(p.z());
    s->set_qw(1.0);
  }
  return r;
}

TEST(LiveGlove, TakesTheLatestPoseAndRefusesBadOnesWhole) {
  SimHarness h;
  sim::SimRequest noise;
  noise.set_glove_noise_m(0.0);
  ASSERT_TRUE(h.board.handle(noise).ok());
  h.run(5);
  sim::SimResponse r = h.board.handle(livePose(1000, {-0.4, 0.1, 0.3}));
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.live_glove().active());
  EXPECT_EQ(r.live_glove().received(), 1u);
  h.run(40);
  EXPECT_NEAR(h.board.glove().lastTruePose(0).position_m[0], -0.4, 1e-12);
  EXPECT_NEAR(h.board.glove().lastTruePose(2).position_m[0], -0.28, 1e-12);
  // An older pose is counted as stale and not played; a newer one is.
  r = h.board.handle(livePose(500, {-0.2, 0.0, 0.3}));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.live_glove().stale(), 1u);
  EXPECT_EQ(r.live_glove().latest_time_us(), 1000u);
  h.run(40);
  EXPECT_NEAR(h.board.glove().lastTruePose(0).position_m[0], -0.4, 1e-12);
  // A request with a bad pose takes none of its poses.
  sim::SimRequest bad = livePose(2000, {-0.3, 0.0, 0.3});
  *bad.mutable_live_glove()->add_poses() = livePose(3000, {-0.3, 0.0, 0.3}).live_glove().poses(0);
  bad.mutable_live_glove()->mutable_poses(1)->mutable_sensors(2)->set_qw(0.5);
  r = h.board.handle(bad);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("live_glove pose 1, sensor 2: quaternion"), std::string::npos) << r.error();
  sim::SimRequest three = livePose(2000, {-0.3, 0.0, 0.3});
  three.mutable_live_glove()->mutable_poses(0)->mutable_sensors()->RemoveLast();
  EXPECT_NE(h.board.handle(three).error().find("3 sensors"), std::string::npos);
  EXPECT_FALSE(h.board.handle(livePose(2000, {NAN, 0.0, 0.3})).ok());
  EXPECT_FALSE(h.board.handle(livePose(2000, {6.0, 0.0, 0.3})).ok());
  sim::SimRequest status;
  status.mutable_live_glove();
  r = h.board.handle(status);
  EXPECT_EQ(r.live_glove().received(), 2u);
  h.run(40);
  EXPECT_NEAR(h.board.glove().lastTruePose(0).position_m[0], -0.4, 1e-12);
  // A glove playback ends the live hand.
  sim::SimRequest play;
  play.mutable_play_glove();
  ASSERT_TRUE(h.board.handle(play).ok());
  EXPECT_FALSE(h.board.handle(status).live_glove().active());
}

TEST(LiveGlove, DrivesTheArmInTeleoperation) {
  SimHarness h;
  h.hello();
  sim::SimRequest noise;
  noise.set_glove_noise_m(0.0005);  // the glove's own sensor noise stays on the live hand
  ASSERT_TRUE(h.board.handle(noise).ok());
  const Eigen::Vector3d centre(-0.45, 0.0, 0.30);
  constexpr double kRadius = 0.05, kPeriod_s = 4.0;
  ASSERT_TRUE(h.board.handle(livePose(0, centre + Eigen::Vector3d(kRadius, 0, 0))).ok());
  h.run(500);  // the hand holds still before teleoperation starts
  const apprentice_link_CommandAck* ack = fw::testing::startTeleop(h, false);
  ASSERT_NE(ack, nullptr);
  ASSERT_EQ(ack->result, apprentice_link_Result_RESULT_OK) << ack->detail;
  const Eigen::Vector3d tool0 = h.fw->toolPose().translation();
  // The sender's hand goes round the circle twice, a pose every 20 ms of its own clock.
  double worst_radial = 0, lo_x = 1, hi_x = -1, lo_y = 1, hi_y = -1, worst_z = 0;
  for (int i = 1; i <= 8000; ++i) {
    if (i % 20 == 0) {
      const double a = 2 * M_PI * (i * 1e-3) / kPeriod_s;
      const Eigen::Vector3d hand = centre + kRadius * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
      ASSERT_TRUE(h.board.handle(livePose(uint64_t(i) * 1000, hand)).ok());
    }
    h.tick();
    const Eigen::Vector3d d = h.fw->toolPose().translation() - tool0;  // the tool's start is the circle's (r, 0)
    if (i < 500) continue;                                              // following delay
    worst_radial = std::max(worst_radial, std::abs(std::hypot(d.x() + kRadius, d.y()) - kRadius));
    worst_z = std::max(worst_z, std::abs(d.z()));
    lo_x = std::min(lo_x, d.x());
    hi_x = std::max(hi_x, d.x());
    lo_y = std::min(lo_y, d.y());
    hi_y = std::max(hi_y, d.y());
  }
  EXPECT_EQ(h.fw->faults(), 0u);
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_TELEOP);
  // Measured: 2.3 mm off the circle at worst, 1.1 mm in height, 10.1 cm across.
  EXPECT_LT(worst_radial, 0.005);
  EXPECT_LT(worst_z, 0.005);
  EXPECT_GT(hi_x - lo_x, 0.09);
  EXPECT_GT(hi_y - lo_y, 0.09);
  sim::SimRequest status;
  status.mutable_live_glove();
  const sim::SimResponse r = h.board.handle(status);
  EXPECT_EQ(r.live_glove().received(), 401u);
  EXPECT_EQ(r.live_glove().stale(), 0u);
}

// What the viewer draws (apprentice-firmware --viewer; the window itself is tested under Xvfb
// by hil_viewer_under_xvfb): the table, the objects, the arm; in teleoperation with a fixture
// its lines through the tool, the active one marked, and the state with its k in the text.
TEST(LiveGlove, TheViewerShowsTheWorldAndTheFixtureAtWork) {
  SimHarness h;
  h.hello();
  sim::ViewerFrame f = h.board.viewerFrame();
  const size_t robot = h.world.robotParts().size();
  EXPECT_EQ(f.solids.size(), 1 + robot);  // the default scene: the table, no objects
  EXPECT_TRUE(f.lines.empty());
  EXPECT_NE(f.text.find("arm idle"), std::string::npos) << f.text;
  const auto m = fw::testing::encodeModel(*fw::testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}));
  ASSERT_EQ(fw::testing::uploadModel(h, m, wire::crc32(m.data(), m.size())).result, apprentice_link_Result_RESULT_OK);
  sim::SimRequest noise;
  noise.set_glove_noise_m(0.0005);
  ASSERT_TRUE(h.board.handle(noise).ok());
  const Eigen::Vector3d start(-0.45, 0.0, 0.30);
  ASSERT_TRUE(h.board.handle(livePose(0, start)).ok());
  h.run(300);
  const apprentice_link_CommandAck* ack = fw::testing::startTeleop(h, true);
  ASSERT_NE(ack, nullptr);
  ASSERT_EQ(ack->result, apprentice_link_Result_RESULT_OK) << ack->detail;
  for (int i = 1; i <= 3000; ++i) {  // the hand moves along y at 5 cm/s
    if (i % 20 == 0) {
      ASSERT_TRUE(h.board.handle(livePose(uint64_t(i) * 1000, start + Eigen::Vector3d(0, 0.05 * i * 1e-3, 0))).ok());
    }
    h.tick();
  }
  f = h.board.viewerFrame();
  ASSERT_EQ(f.lines.size(), 3u);
  EXPECT_EQ(f.lines[1].thickness_px, 5);  // the y line is the active state
  EXPECT_EQ(f.lines[0].thickness_px, 2);
  const sim::RigidPose tcp = h.world.toolPose();
  EXPECT_NEAR((f.lines[1].from_m[1] + f.lines[1].to_m[1]) / 2, tcp.position_m[1], 1e-9);
  EXPECT_NE(f.text.find("teleoperation; fixture state 2 of 3, k = "), std::string::npos) << f.text;
}

}  // namespace
}  // namespace apprentice::hil
