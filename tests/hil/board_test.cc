// The simulated board as apprentice-firmware assembles it: its sim-endpoint requests (the one
// handler: scenes, ground truth, the operator, glove playback and noise, the cameras), firmware time across
// scene loads, the optional device slots as the firmware sees them, and the one static
// firmware storage.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "tests/hil/sim_harness.h"
#include "tests/sim/test_objects.h"

namespace apprentice::hil {
namespace {

sim::Scene sceneWithCube(double mass_kg = 0.1) {
  sim::Scene s = sim::defaultScene();
  *s.add_objects() = sim::testing::restingObject("cube", sim::SceneObject::SHAPE_BOX, -0.5, 0, 0.04, 0.04, 0.04, mass_kg);
  return s;
}

TEST(SimBoard, ServesScenesAndGroundTruthInFirmwareTime) {
  SimHarness h;
  h.run(5);
  sim::SimRequest req;
  req.set_id(7);
  *req.mutable_load_scene() = sceneWithCube();
  sim::SimResponse r = h.board.handle(req);
  EXPECT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.id(), 7u);
  ASSERT_EQ(r.poses_size(), 1);
  EXPECT_EQ(r.poses(0).name(), "cube");
  EXPECT_NEAR(r.poses(0).pose().position_m().x(), -0.5, 1e-9);
  // The world starts over, firmware time does not: 5 ms before the load, 5 after.
  EXPECT_EQ(r.time_us(), 5000u);
  h.run(5);
  sim::SimRequest t;
  t.set_id(8);
  t.set_get_time(true);
  r = h.board.handle(t);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.time_us(), 10000u);
  EXPECT_EQ(h.world.time_us(), 5000u);
  // A bad scene is refused with the reason; the world keeps its cube.
  *req.mutable_load_scene() = sceneWithCube(0.0);
  req.set_id(9);
  r = h.board.handle(req);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.id(), 9u);
  EXPECT_NE(r.error().find("mass_kg"), std::string::npos) << r.error();
  EXPECT_EQ(r.poses_size(), 0);
  sim::SimRequest p;
  p.set_get_poses(true);
  r = h.board.handle(p);
  EXPECT_TRUE(r.ok());
  ASSERT_EQ(r.poses_size(), 1);
  EXPECT_EQ(r.poses(0).name(), "cube");
  r = h.board.handle(sim::SimRequest{});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("no body"), std::string::npos) << r.error();
}

TEST(SimBoard, OperatorAndGloveRequestsChangeNothingWhenRefused) {
  SimHarness h;
  sim::SimRequest noise;
  noise.set_glove_noise_m(0.004);
  ASSERT_TRUE(h.board.handle(noise).ok());
  EXPECT_EQ(h.board.glove().noise_m(), 0.004);
  noise.set_glove_noise_m(-1.0);
  EXPECT_FALSE(h.board.handle(noise).ok());
  EXPECT_EQ(h.board.glove().noise_m(), 0.004);

  // A path of one point is refused; nothing starts, the noise stays.
  sim::SimRequest start;
  auto* so = start.mutable_start_operator();
  auto* v = so->add_path_m();
  v->set_x(0.4);
  so->mutable_options()->set_glove_noise_m(0.002);
  sim::SimResponse r = h.board.handle(start);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(h.board.activeOperator(), nullptr);
  EXPECT_EQ(h.board.glove().noise_m(), 0.004);

  v = so->add_path_m();
  v->set_x(0.4);
  v->set_y(0.1);
  h.run(3);
  r = h.board.handle(start);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.operator_status().active());
  EXPECT_EQ(r.operator_status().start_us(), 3000u);
  EXPECT_NEAR(r.operator_status().path_length_m(), 0.1, 1e-12);
  EXPECT_EQ(h.board.glove().noise_m(), 0.002);
  ASSERT_NE(h.board.activeOperator(), nullptr);

  // A recording with a frame of three sensors is refused: the operator plays on.
  sim::SimRequest play;
  auto* f = play.mutable_play_glove()->add_frames();
  for (int s = 0; s < 3; ++s) f->add_sensors()->set_qw(1.0);
  r = h.board.handle(play);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("sensors"), std::string::npos) << r.error();
  sim::SimRequest get;
  get.set_get_operator(true);
  EXPECT_TRUE(h.board.handle(get).operator_status().active());
  // An empty recording returns the glove to its built-in motion and ends the operator.
  play.mutable_play_glove()->clear_frames();
  ASSERT_TRUE(h.board.handle(play).ok());
  EXPECT_TRUE(h.board.handle(get).operator_status().stopped());
  sim::SimRequest stop;
  stop.set_stop_operator(true);
  EXPECT_TRUE(h.board.handle(stop).ok());
}

// The Hello names the devices the board has; a command for a device it lacks is "not
// supported", and the rest of the board serves as before.
TEST(SimBoard, DevicesAreOptionalSlots) {
  {
    SimHarness h;
    h.hello();
    const auto* hello = h.last(apprentice_link_Envelope_hello_tag);
    ASSERT_NE(hello, nullptr);
    EXPECT_EQ(hello->body.hello.devices, (1u << apprentice_link_Device_DEVICE_ARM) |
                                             (1u << apprentice_link_Device_DEVICE_GRIPPER) |
                                             (1u << apprentice_link_Device_DEVICE_GLOVE));
  }
  sim::BoardOptions o;
  o.devices.glove = false;
  o.devices.gripper = false;
  SimHarness h(o);
  EXPECT_EQ(h.board.hal().devices.glove, nullptr);
  EXPECT_EQ(h.board.hal().devices.gripper, nullptr);
  ASSERT_NE(h.board.hal().devices.arm, nullptr);
  h.hello();
  EXPECT_EQ(h.last(apprentice_link_Envelope_hello_tag)->body.hello.devices,
            1u << apprentice_link_Device_DEVICE_ARM);
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_gripper_tag;
  e.body.gripper.mode = apprentice_link_GripperCommand_Mode_MODE_CLOSE;
  uint32_t seq = h.send(e);
  h.tick();
  ASSERT_NE(h.ackFor(seq), nullptr);
  EXPECT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_NOT_SUPPORTED);
  e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_teleop_tag;
  e.body.teleop.enable = true;
  seq = h.send(e);
  h.tick();
  EXPECT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_NOT_SUPPORTED);
  e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_telemetry_config_tag;
  e.body.telemetry_config.telemetry_hz = 100;
  e.body.telemetry_config.glove = true;
  seq = h.send(e);
  h.tick();
  EXPECT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_NOT_SUPPORTED);
  EXPECT_STREQ(h.ackFor(seq)->detail, "this board has no glove");
  e.body.telemetry_config.glove = false;
  seq = h.send(e);
  h.keep_telemetry = true;
  h.run(20);
  EXPECT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_OK);
  const auto* t = h.last(apprentice_link_Envelope_telemetry_tag);
  ASSERT_NE(t, nullptr);
  EXPECT_FALSE(t->body.telemetry.has_gripper);
  EXPECT_TRUE(t->body.telemetry.has_tool);
  // The arm still moves.
  Eigen::Isometry3d goal = h.fw->toolPose();
  goal.translation().z() -= 0.05;
  h.moveTool(goal);
  EXPECT_LT((h.fw->toolPose().translation() - goal.translation()).norm(), 3e-3);
  EXPECT_EQ(h.count(apprentice_link_Envelope_glove_tag), 0u);
}

TEST(SimBoard, CamerasAnswerFramesTargetsAndTheirTruth) {
  SimHarness h(sceneWithCube());
  h.run(3);
  sim::SimRequest req;
  req.set_grab_frame("scene");
  sim::SimResponse r = h.board.handle(req);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.frame().camera(), "scene");
  EXPECT_EQ(r.frame().width(), 640u);
  EXPECT_EQ(r.frame().height(), 480u);
  EXPECT_EQ(r.frame().encoding(), "bgr8");
  EXPECT_EQ(r.frame().data().size(), size_t(640 * 480 * 3));
  EXPECT_EQ(r.frame().time_us(), 3000u);  // taken between two ticks, in firmware time
  req.set_grab_frame("ceiling");
  r = h.board.handle(req);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("scene, wrist"), std::string::npos) << r.error();
  sim::SimRequest t;
  t.mutable_show_target()->set_squares_x(1);
  r = h.board.handle(t);
  EXPECT_FALSE(r.ok());
  sim::SimRequest g;
  g.set_get_cameras(true);
  r = h.board.handle(g);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.cameras_size(), 2);
  EXPECT_EQ(r.cameras(1).name(), "wrist");
  // A scene with a texture that is not there is refused whole: the cube stays.
  sim::Scene bad = sceneWithCube();
  bad.mutable_objects(0)->set_texture("/nonexistent/texture.png");
  sim::SimRequest l;
  *l.mutable_load_scene() = bad;
  r = h.board.handle(l);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("/nonexistent/texture.png"), std::string::npos) << r.error();
  ASSERT_EQ(h.world.scene().objects_size(), 1);
  EXPECT_TRUE(h.world.scene().objects(0).texture().empty());
  // A board without cameras says so.
  sim::BoardOptions o;
  o.devices.cameras = false;
  hal::fake::FakeByteLink link;
  sim::SimulatedBoard blind(link, o);
  r = blind.handle(req);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("no cameras"), std::string::npos) << r.error();
}

TEST(SimBoard, GroundTruthIsRefusedUntilRevealed) {
  sim::BoardOptions o = boardOptions(sceneWithCube());
  o.ground_truth = false;
  SimHarness h(o);
  h.run(2);
  sim::SimRequest poses;
  poses.set_get_poses(true);
  sim::SimResponse r = h.board.handle(poses);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("ground truth is refused"), std::string::npos) << r.error();
  sim::SimRequest cameras;
  cameras.set_get_cameras(true);
  EXPECT_FALSE(h.board.handle(cameras).ok());
  // What a perception run needs is served, without poses in the answers.
  sim::SimRequest grab;
  grab.set_grab_frame("scene");
  r = h.board.handle(grab);
  EXPECT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.poses_size(), 0);
  sim::SimRequest time;
  time.set_get_time(true);
  r = h.board.handle(time);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.poses_size(), 0);
  EXPECT_EQ(h.board.groundTruthRefused(), 2u);
  // Afterwards, to score.
  sim::SimRequest reveal;
  reveal.set_reveal_ground_truth(true);
  EXPECT_TRUE(h.board.handle(reveal).ok());
  r = h.board.handle(poses);
  EXPECT_TRUE(r.ok());
  ASSERT_EQ(r.poses_size(), 1);
  EXPECT_EQ(r.poses(0).name(), "cube");
}

sim::SimRequest streamRequest(const std::string& camera, double interval_s, uint32_t max_queued = 0) {
  sim::SimRequest r;
  r.mutable_stream_frames()->set_camera(camera);
  r.mutable_stream_frames()->set_interval_s(interval_s);
  r.mutable_stream_frames()->set_max_queued(max_queued);
  return r;
}

sim::SimResponse takeFrames(sim::SimulatedBoard& board, uint32_t n) {
  sim::SimRequest r;
  r.set_take_frames(n);
  return board.handle(r);
}

TEST(SimBoard, StreamsFramesAtFixedInstantsOfFirmwareTime) {
  sim::BoardOptions o = boardOptions(sceneWithCube());
  o.ground_truth = false;  // a perception run streams frames too
  SimHarness h(o);
  h.run(2);
  sim::SimResponse r = h.board.handle(streamRequest("scene", 0.01, 3));
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.frame_stream().active());
  EXPECT_EQ(r.frame_stream().next_us(), 2000u);
  // The first frame at the next tick, then on the grid start + k x 10 ms; the fourth finds the
  // queue full and is dropped, counted.
  h.run(35);
  r = takeFrames(h.board, 2);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.poses_size(), 0);
  ASSERT_EQ(r.frames_size(), 2);
  EXPECT_EQ(r.frames(0).time_us(), 3000u);
  EXPECT_EQ(r.frames(1).time_us(), 12000u);
  EXPECT_EQ(r.frames(0).camera(), "scene");
  EXPECT_EQ(r.frames(0).data().size(), size_t(640 * 480 * 3));
  EXPECT_EQ(r.frame_stream().grabbed(), 4u);
  EXPECT_EQ(r.frame_stream().dropped(), 1u);
  EXPECT_EQ(r.frame_stream().queued(), 1u);
  EXPECT_EQ(r.frame_stream().next_us(), 42000u);
  // Bad requests change nothing.
  for (const sim::SimRequest& bad : {streamRequest("ceiling", 0.01), streamRequest("scene", -1),
                                     streamRequest("scene", 1e-4), streamRequest("scene", 0.01, 1000)}) {
    r = h.board.handle(bad);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error().find("stream_frames"), std::string::npos) << r.error();
  }
  r = takeFrames(h.board, 0);
  ASSERT_EQ(r.frames_size(), 1);
  EXPECT_EQ(r.frames(0).time_us(), 22000u);
  EXPECT_EQ(r.frame_stream().grabbed(), 4u);
  EXPECT_TRUE(r.frame_stream().active());
  // Stopped, the frames already grabbed stay to be taken and no more come.
  h.run(10);  // 42 ms: one more
  r = h.board.handle(streamRequest("", 0));
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE(r.frame_stream().active());
  h.run(30);
  r = takeFrames(h.board, 0);
  ASSERT_EQ(r.frames_size(), 1);
  EXPECT_EQ(r.frames(0).time_us(), 42000u);
  EXPECT_EQ(r.frame_stream().grabbed(), 5u);
  EXPECT_EQ(takeFrames(h.board, 0).frames_size(), 0);
  // One answer carries what fits in a sim message (four 640 x 480 frames).
  ASSERT_TRUE(h.board.handle(streamRequest("wrist", 0.001, 10)).ok());
  h.run(6);
  r = takeFrames(h.board, 0);
  EXPECT_EQ(r.frames_size(), 4);
  EXPECT_EQ(r.frames(0).camera(), "wrist");
  EXPECT_EQ(r.frame_stream().grabbed(), 6u);
  // A scene load stops the stream.
  sim::SimRequest load;
  *load.mutable_load_scene() = sceneWithCube();
  ASSERT_TRUE(h.board.handle(load).ok());
  h.run(5);
  r = takeFrames(h.board, 0);
  EXPECT_EQ(r.frames_size(), 2);
  EXPECT_FALSE(r.frame_stream().active());
  EXPECT_EQ(r.frame_stream().grabbed(), 6u);
}

TEST(SimBoard, MovesAnObjectAsSomeoneWouldOrRefusesWithTheReason) {
  sim::Scene scene = sceneWithCube();
  *scene.add_objects() = sim::testing::restingObject("block", sim::SceneObject::SHAPE_BOX, -0.3, 0.2, 0.06, 0.04, 0.03, 0.1);
  sim::BoardOptions o = boardOptions(scene);
  o.ground_truth = false;  // moving tells nothing, so it is served
  SimHarness h(o);
  h.run(20);
  auto move = [&](const std::string& name, double x, double y, double z, double yaw_deg) {
    sim::SimRequest r;
    r.mutable_move_object()->set_name(name);
    sim::Pose3* p = r.mutable_move_object()->mutable_pose();
    p->mutable_position_m()->set_x(x);
    p->mutable_position_m()->set_y(y);
    p->mutable_position_m()->set_z(z);
    const double half = yaw_deg * M_PI / 360.0;
    p->set_qw(std::cos(half));
    p->set_qz(std::sin(half));
    return h.board.handle(r);
  };
  sim::SimResponse r = move("cube", -0.45, -0.1, 0.0201, 30.0);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.poses_size(), 0);
  h.run(300);
  sim::RigidPose cube = h.world.objectPose("cube");
  EXPECT_NEAR(cube.position_m[0], -0.45, 1e-3);
  EXPECT_NEAR(cube.position_m[1], -0.1, 1e-3);
  EXPECT_NEAR(cube.position_m[2], 0.02, 1e-3);
  EXPECT_NEAR(std::atan2(cube.rotation[1][0], cube.rotation[0][0]) * 180.0 / M_PI, 30.0, 0.5);
  // Refused with the reason, nothing moves: unknown, into the table, into the block, not a
  // unit quaternion.
  const std::vector<std::pair<sim::SimResponse, std::string>> refused = {
      {move("ball", -0.5, 0, 0.02, 0), "ball"},
      {move("cube", -0.5, 0, 0.0, 0), "cube"},
      {move("block", -0.45, -0.1, 0.0201, 0), "block"},
      {move("cube", NAN, 0, 0.02, 0), "cube"}};
  for (const auto& [resp, name] : refused) {
    EXPECT_FALSE(resp.ok());
    EXPECT_NE(resp.error().find("move_object"), std::string::npos) << resp.error();
    EXPECT_NE(resp.error().find(name), std::string::npos) << resp.error();
  }
  h.run(50);
  cube = h.world.objectPose("cube");
  EXPECT_NEAR(cube.position_m[0], -0.45, 1e-3);
  EXPECT_NEAR(h.world.objectPose("block").position_m[0], -0.3, 1e-3);
}

TEST(SimBoard, OneBoardAtATimeHoldsTheStaticFirmware) {
  hal::fake::FakeByteLink link1, link2;
  sim::BoardOptions o;
  o.static_firmware = true;
  {
    sim::SimulatedBoard first(link1, o);
    EXPECT_THROW(sim::SimulatedBoard(link2, o), Error);
    o.static_firmware = false;
    sim::SimulatedBoard beside(link2, o);  // on the heap, beside it
    beside.tick();
    first.tick();
    EXPECT_EQ(first.firmware().ticks(), 1u);
    o.static_firmware = true;
  }
  sim::SimulatedBoard again(link1, o);
  again.tick();
  EXPECT_EQ(again.firmware().ticks(), 1u);
}

}  // namespace
}  // namespace apprentice::hil
