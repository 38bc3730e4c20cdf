// The firmware core on the fake board, driven through real frames.
#include "firmware/core/firmware.h"

#include <gtest/gtest.h>

#include <array>
#include <random>

#include "wire/crc32.h"
#include "tests/firmware/fixture_models.h"
#include "tests/firmware/fw_harness.h"

namespace apprentice::fw {
namespace {

using testing::Harness;

Vector6d home() {
  Vector6d q;
  q << 0, -1.571, 1.571, -1.571, -1.571, 0;
  return q;
}

TEST(Firmware, HoldsStillAgainstGravityWithoutCommands) {
  Harness h;
  h.init();
  h.run(2000);
  EXPECT_LT((h.jointPositions() - home()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Firmware, AnswersHelloAndRefusesMismatchedSchema) {
  Harness h;
  h.init();
  h.hello(proto::kProtocolVersion, proto::kSchemaHash ^ 0xdeadbeef);
  const auto* r = h.last(apprentice_link_Envelope_hello_tag);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->body.hello.accepted);
  EXPECT_NE(std::string(r->body.hello.reason).find("schema hash"), std::string::npos);
  EXPECT_EQ(r->body.hello.schema_hash, proto::kSchemaHash);
  EXPECT_FALSE(h.fw->handshaken());
  // A command from the refused peer is not served.
  const uint32_t seq = h.jointMove(home());
  h.tick();
  ASSERT_NE(h.ackFor(seq), nullptr);
  EXPECT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_NOT_HANDSHAKEN);
  EXPECT_EQ(h.fw->linkCounters().not_handshaken, 1u);

  h.hello(proto::kProtocolVersion + 1, proto::kSchemaHash);
  EXPECT_NE(std::string(h.last(apprentice_link_Envelope_hello_tag)->body.hello.reason).find("protocol version"),
            std::string::npos);
  h.hello();
  EXPECT_TRUE(h.last(apprentice_link_Envelope_hello_tag)->body.hello.accepted);
  EXPECT_TRUE(h.fw->handshaken());
  EXPECT_STREQ(h.last(apprentice_link_Envelope_hello_tag)->body.hello.board, "fake");
}

TEST(Firmware, JointMoveReachesTargetAndReportsCompletion) {
  Harness h;
  h.start();
  Vector6d target = home();
  target[0] += 0.8;
  target[1] += 0.3;
  target[4] -= 0.5;
  const uint32_t seq = h.jointMove(target);
  h.tick();
  ASSERT_NE(h.ackFor(seq), nullptr);
  ASSERT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_OK) << h.ackFor(seq)->detail;
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_JOINT_MOVE);
  // The host keeps the link alive with heartbeats while the arm moves.
  ASSERT_TRUE(h.runUntil([&] {
    if (h.fw->ticks() % 50 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
    return h.idle();
  }, 10000));
  h.run(500);
  EXPECT_LT((h.jointPositions() - target).cwiseAbs().maxCoeff(), 2e-3);
  const auto* t = h.last(apprentice_link_Envelope_telemetry_tag);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->body.telemetry.motion_seq, seq);
  EXPECT_EQ(t->body.telemetry.motion_result, apprentice_link_Result_RESULT_OK);
  EXPECT_EQ(t->body.telemetry.motion, apprentice_link_MotionState_MOTION_IDLE);
  EXPECT_EQ(h.fw->faults(), 0u);
}

TEST(Firmware, CartesianMoveFollowsAStraightLine) {
  Harness h;
  h.start();
  const Eigen::Isometry3d start = h.fw->toolPose();
  Eigen::Isometry3d goal = start;
  goal.translation() += Eigen::Vector3d(0.10, 0.15, -0.12);
  const uint32_t seq = h.cartesianMove(goal, 0.2f);
  h.tick();
  ASSERT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_OK) << h.ackFor(seq)->detail;
  const Eigen::Vector3d dir = (goal.translation() - start.translation()).normalized();
  double worst = 0.0;
  ASSERT_TRUE(h.runUntil([&] {
    if (h.fw->ticks() % 50 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
    const Eigen::Vector3d d = h.fw->toolPose().translation() - start.translation();
    worst = std::max(worst, (d - dir * d.dot(dir)).norm());
    return h.idle();
  }, 10000));
  h.run(300);
  EXPECT_LT((h.fw->toolPose().translation() - goal.translation()).norm(), 2e-3);
  EXPECT_LT(worst, 3e-3);  // measured tool path stays within 3 mm of the line
}

TEST(Firmware, RejectsTargetsOutsideLimitsAndWorkspace) {
  Harness h;
  h.start();
  Vector6d bad = home();
  bad[2] = 3.5;  // elbow limit is pi
  uint32_t s1 = h.jointMove(bad);
  Eigen::Isometry3d below = h.fw->toolPose();
  below.translation().z() = -0.2;  // under the table
  uint32_t s2 = h.cartesianMove(below);
  Eigen::Isometry3d far = h.fw->toolPose();
  far.translation() << -0.9, 0.6, 0.2;  // inside the box but out of reach
  uint32_t s3 = h.cartesianMove(far);
  Vector6d nan = home();
  nan[0] = NAN;
  uint32_t s4 = h.jointMove(nan);
  h.tick();
  EXPECT_EQ(h.ackFor(s1)->result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(h.ackFor(s2)->result, apprentice_link_Result_RESULT_UNREACHABLE);
  EXPECT_EQ(h.ackFor(s3)->result, apprentice_link_Result_RESULT_UNREACHABLE);
  EXPECT_EQ(h.ackFor(s4)->result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_TRUE(h.idle());
}

TEST(Firmware, WatchdogStopsAMoveWhenTheLinkGoesSilent) {
  Harness h;
  h.start();
  Vector6d target = home();
  target[0] += 2.5;  // a long move: ~3 s at half speed
  const uint32_t seq = h.jointMove(target);
  h.tick();
  ASSERT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_OK);
  // Silence from now on. The watchdog must trip 250 ms after the last frame.
  int ticks_to_trip = 0;
  while (!(h.fw->faults() & (1u << apprentice_link_FaultCode_FAULT_WATCHDOG)) && ticks_to_trip < 2000) {
    h.tick();
    ++ticks_to_trip;
  }
  EXPECT_GE(ticks_to_trip, 249);
  EXPECT_LE(ticks_to_trip, 252);
  const auto* f = h.last(apprentice_link_Envelope_fault_tag);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->body.fault.code, apprentice_link_FaultCode_FAULT_WATCHDOG);
  const double q_at_trip = h.jointPositions()[0];
  ASSERT_TRUE(h.runUntil([&] { return h.fw->motion() != apprentice_link_MotionState_MOTION_STOPPING; }, 3000));
  h.run(500);
  // A controlled stop: decelerated to rest well before the target, within the braking
  // distance v^2 / 2a (1.575^2 / 3 = 0.83 rad) plus servo lag.
  EXPECT_LT(h.jointPositions()[0], target[0] - 0.5);
  EXPECT_LT(h.jointPositions()[0] - q_at_trip, 0.9);
  EXPECT_LT(fabs(h.board.arm.state.velocity_rad_s[0]), 1e-2);
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_FAULT);
  // New motions are refused until Reset.
  const uint32_t s2 = h.jointMove(home());
  h.tick();
  EXPECT_EQ(h.ackFor(s2)->result, apprentice_link_Result_RESULT_REJECTED);
  const uint32_t s3 = h.simple(apprentice_link_Envelope_reset_tag);
  h.tick();
  EXPECT_EQ(h.ackFor(s3)->result, apprentice_link_Result_RESULT_OK);
  EXPECT_EQ(h.fw->faults(), 0u);
}

TEST(Firmware, ANoisyLineDoesNotKeepTheWatchdogQuiet) {
  // The host dies mid-move, but the line keeps carrying bytes: garbage, frames with a bad CRC,
  // and frames that decode to nothing. Only valid envelopes count as a live link, so the
  // watchdog trips 250 ms after the last one, as on a silent line.
  Harness h;
  h.start();
  Vector6d target = home();
  target[0] += 2.5;
  const uint32_t seq = h.jointMove(target);
  h.tick();
  ASSERT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_OK);
  std::mt19937 rng(4);
  int ticks_to_trip = 0;
  while (!(h.fw->faults() & (1u << apprentice_link_FaultCode_FAULT_WATCHDOG)) && ticks_to_trip < 2000) {
    std::vector<uint8_t> noise(1 + rng() % 40);
    for (auto& b : noise) b = uint8_t(rng());
    h.injectRaw(noise);
    if (ticks_to_trip % 20 == 0) {  // a heartbeat frame with one bit flipped after its CRC
      apprentice_link_Envelope hb = apprentice_link_Envelope_init_zero;
      hb.which_body = apprentice_link_Envelope_heartbeat_tag;
      std::vector<uint8_t> f = h.frame(hb);
      f[1] ^= 0x04;
      h.injectRaw(f);
    }
    h.tick();
    ++ticks_to_trip;
  }
  EXPECT_GE(ticks_to_trip, 249);
  EXPECT_LE(ticks_to_trip, 252);
  ASSERT_TRUE(h.runUntil([&] { return h.fw->motion() != apprentice_link_MotionState_MOTION_STOPPING; }, 3000));
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_FAULT);
  EXPECT_GT(h.fw->linkCounters().bad_crc + h.fw->linkCounters().bad_cobs, 10u);
}

TEST(Firmware, EStopHoldsAndLatches) {
  Harness h;
  h.start();
  Vector6d target = home();
  target[0] += 1.0;
  h.jointMove(target);
  h.run(300);
  const uint32_t s = h.simple(apprentice_link_Envelope_estop_tag);
  h.tick();
  EXPECT_EQ(h.ackFor(s)->result, apprentice_link_Result_RESULT_OK);
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_ESTOP);
  const double q0 = h.jointPositions()[0];
  h.run(1000);
  EXPECT_LT(fabs(h.jointPositions()[0] - q0), 0.15);  // caught while moving, then held
  const double q1 = h.jointPositions()[0];
  h.run(1000);
  EXPECT_LT(fabs(h.jointPositions()[0] - q1), 1e-3);
  const uint32_t s2 = h.jointMove(home());
  h.tick();
  EXPECT_EQ(h.ackFor(s2)->result, apprentice_link_Result_RESULT_REJECTED);
}

TEST(Firmware, ARetryIsAnsweredAgainNotRunTwice) {
  Harness h;
  h.start();
  apprentice_link_Envelope move = apprentice_link_Envelope_init_zero;
  move.which_body = apprentice_link_Envelope_joint_move_tag;
  move.body.joint_move.position_rad_count = 6;
  Vector6d target = home();
  target[0] += 0.5;
  for (int i = 0; i < 6; ++i) move.body.joint_move.position_rad[i] = float(target[i]);
  const uint32_t first = h.send(move);
  h.tick();
  ASSERT_EQ(h.ackFor(first)->result, apprentice_link_Result_RESULT_OK);
  // After an e-stop a new move is refused; a retry of the first one gets its answer again.
  h.simple(apprentice_link_Envelope_estop_tag);
  h.tick();
  apprentice_link_Envelope retry = move;
  retry.retry_of = first;
  h.send(retry);
  h.tick();
  size_t answers = 0;
  for (const auto& e : h.received)
    if (e.which_body == apprentice_link_Envelope_command_ack_tag && e.body.command_ack.command_seq == first) {
      ++answers;
      EXPECT_EQ(e.body.command_ack.result, apprentice_link_Result_RESULT_OK);
    }
  EXPECT_EQ(answers, 2u);
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_ESTOP) << "the retry did not run the move again";
}

TEST(Firmware, ARetryOfALostFirstTryRunsOnceUnderTheFirstSeq) {
  Harness h;
  h.start();
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_set_param_tag;
  strcpy(e.body.set_param.name, "watchdog_ms");
  e.body.set_param.value = 400.0f;
  const uint32_t lost = ++h.host_seq;  // the first try never arrives
  e.retry_of = lost;
  h.send(e);
  h.tick();
  ASSERT_NE(h.ackFor(lost), nullptr);
  EXPECT_EQ(h.ackFor(lost)->result, apprentice_link_Result_RESULT_OK);
  EXPECT_FLOAT_EQ(h.fw->params().get(Param::kWatchdog_ms), 400.0f);
  // The first try turns up late (a delayed frame) after the value was changed again: it is
  // answered as before and not run.
  apprentice_link_Envelope change = e;
  change.retry_of = 0;
  change.body.set_param.value = 300.0f;
  h.send(change);
  h.tick();
  apprentice_link_Envelope late = e;
  late.retry_of = 0;
  late.seq = lost;  // as it was numbered when it was sent
  uint8_t payload[wire::kMaxEnvelopeSize];
  pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
  ASSERT_TRUE(pb_encode(&os, apprentice_link_Envelope_fields, &late));
  std::vector<uint8_t> frame(wire::kMaxFrameSize);
  frame.resize(wire::encodeFrame(payload, os.bytes_written, frame.data(), frame.size()));
  h.injectRaw(frame);
  h.tick();
  EXPECT_FLOAT_EQ(h.fw->params().get(Param::kWatchdog_ms), 300.0f);
}

TEST(Firmware, TorqueIsClampedAndPersistentSaturationIsAFault) {
  Harness h;
  h.start();
  h.board.arm.disturbance_nm[1] = 0;
  h.emulate_gravity = false;
  for (int i = 0; i < 6; ++i) h.board.arm.disturbance_nm[i] = 0.0;
  h.board.arm.disturbance_nm[3] = 200.0;  // pushes joint 4 far beyond what 28 N m can hold
  h.run(400);
  for (int i = 0; i < 6; ++i) EXPECT_LE(fabs(h.fw->commandedTorque()[i]), h.board.arm.lim[i].torque_max_nm + 1e-9);
  EXPECT_TRUE(h.fw->faults() & (1u << apprentice_link_FaultCode_FAULT_TORQUE_LIMIT));
}

TEST(Firmware, GripperClosesToForceOnAnObjectAndOpens) {
  Harness h;
  h.start();
  h.board.gripper.object_width_m = 0.05;
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_gripper_tag;
  e.body.gripper.mode = apprentice_link_GripperCommand_Mode_MODE_CLOSE;
  e.body.gripper.force_n = 30.0f;
  const uint32_t seq = h.send(e);
  h.tick();
  ASSERT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_OK);
  ASSERT_TRUE(h.runUntil([&] { return !h.fw->gripper().moving(); }, 5000));
  EXPECT_TRUE(h.fw->gripper().contact());
  EXPECT_NEAR(h.board.gripper.reading.force_n, 30.0, 1.0);
  EXPECT_NEAR(h.board.gripper.reading.width_m, 0.05, 0.003);
  e.body.gripper.mode = apprentice_link_GripperCommand_Mode_MODE_OPEN;
  h.send(e);
  h.tick();
  ASSERT_TRUE(h.runUntil([&] { return !h.fw->gripper().moving(); }, 5000));
  EXPECT_GT(h.board.gripper.reading.width_m, 0.084);
  // Closing on nothing ends without contact at the closed stop.
  h.board.gripper.object_width_m = 0.0;
  e.body.gripper.mode = apprentice_link_GripperCommand_Mode_MODE_CLOSE;
  h.send(e);
  h.tick();
  ASSERT_TRUE(h.runUntil([&] { return !h.fw->gripper().moving(); }, 5000));
  EXPECT_FALSE(h.fw->gripper().contact());
  EXPECT_LT(h.board.gripper.reading.width_m, 0.001);
  // Position mode.
  e.body.gripper.mode = apprentice_link_GripperCommand_Mode_MODE_POSITION;
  e.body.gripper.width_m = 0.03f;
  h.send(e);
  h.tick();
  ASSERT_TRUE(h.runUntil([&] { return !h.fw->gripper().moving(); }, 5000));
  EXPECT_NEAR(h.board.gripper.reading.width_m, 0.03, 0.0015);
}

TEST(Firmware, ParametersSetGetPersist) {
  Harness h;
  h.start();
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_set_param_tag;
  strcpy(e.body.set_param.name, "watchdog_ms");
  e.body.set_param.value = 500.0f;
  e.body.set_param.persist = true;
  const uint32_t s1 = h.send(e);
  strcpy(e.body.set_param.name, "bogus");
  const uint32_t s2 = h.send(e);
  strcpy(e.body.set_param.name, "watchdog_ms");
  e.body.set_param.value = -3.0f;
  const uint32_t s3 = h.send(e);
  h.tick();
  EXPECT_EQ(h.ackFor(s1)->result, apprentice_link_Result_RESULT_OK);
  EXPECT_EQ(h.ackFor(s2)->result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(h.ackFor(s3)->result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_FLOAT_EQ(h.fw->params().get(Param::kWatchdog_ms), 500.0f);
  // A firmware restarted on the same store comes up with the persisted value.
  Firmware again(h.board.hal(), defaultFirmwareConfig());
  ASSERT_EQ(again.init(), hal::Status::kOk);
  EXPECT_FLOAT_EQ(again.params().get(Param::kWatchdog_ms), 500.0f);
}

// Uploads image in chunks; returns the ack of the final chunk.
apprentice_link_CommandAck upload(Harness& h, const std::vector<uint8_t>& image, uint32_t crc,
                                  uint32_t kind = 1, size_t chunk = 200) {
  return testing::uploadModel(h, image, crc, kind, chunk);
}

TEST(Firmware, ModelUploadIsCheckedBeforeItIsStored) {
  Harness h;
  h.start();
  const auto good = testing::encodeModel(*testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}));
  auto a = upload(h, good, wire::crc32(good.data(), good.size()));
  EXPECT_EQ(a.result, apprentice_link_Result_RESULT_OK) << a.detail;
  EXPECT_EQ(h.fw->modelGeneration(), 1u);
  EXPECT_EQ(h.fw->fixture().states(), 3);
  // Corrupt image (one bit flipped in transit): refused by the CRC, the stored model stays.
  auto bad = good;
  bad[bad.size() / 2] ^= 0x40;
  a = upload(h, bad, wire::crc32(good.data(), good.size()));
  EXPECT_EQ(a.result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_NE(std::string(a.detail).find("CRC"), std::string::npos) << a.detail;
  EXPECT_EQ(h.fw->modelGeneration(), 1u);
  // A model from another schema: CRC fine, refused by the fixture check.
  auto other = testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}});
  other->schema_hash ^= 0x1;
  const auto foreign = testing::encodeModel(*other);
  a = upload(h, foreign, wire::crc32(foreign.data(), foreign.size()));
  EXPECT_EQ(a.result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_NE(std::string(a.detail).find("fixture model refused"), std::string::npos) << a.detail;
  // Bytes that are no FixtureModel at all.
  std::vector<uint8_t> junk(3000);
  std::mt19937 rng(1);
  for (auto& b : junk) b = static_cast<uint8_t>(rng());
  a = upload(h, junk, wire::crc32(junk.data(), junk.size()));
  EXPECT_EQ(a.result, apprentice_link_Result_RESULT_INVALID);
  // Too large for the store; unknown kind.
  std::vector<uint8_t> huge(200 * 1024, 1);
  a = upload(h, huge, wire::crc32(huge.data(), huge.size()));
  EXPECT_EQ(a.result, apprentice_link_Result_RESULT_INVALID);
  a = upload(h, good, wire::crc32(good.data(), good.size()), 7);
  EXPECT_EQ(a.result, apprentice_link_Result_RESULT_INVALID);
  EXPECT_EQ(h.fw->modelGeneration(), 1u);
  EXPECT_EQ(h.fw->fixture().states(), 3);  // still the first model
  // A second good model supersedes, and survives a restart.
  const auto two = testing::encodeModel(*testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}}));
  a = upload(h, two, wire::crc32(two.data(), two.size()), 1, 256);
  EXPECT_EQ(a.result, apprentice_link_Result_RESULT_OK) << a.detail;
  EXPECT_EQ(h.fw->modelGeneration(), 2u);
  auto again = std::make_unique<Firmware>(h.board.hal(), defaultFirmwareConfig());
  ASSERT_EQ(again->init(), hal::Status::kOk);
  EXPECT_EQ(again->fixture().states(), 2);
}

/// One glove sample now, with the back-of-hand sensor at p (identity orientation).
void pushHand(Harness& h, const Eigen::Vector3d& p) {
  hal::GloveReading r{};
  r.time_us = h.board.clock.now_us;
  for (int k = 0; k < 3; ++k) r.sensor[0].position_m[k] = p[k];
  r.sensor[0].quaternion[0] = 1.0;
  h.board.glove.push(r);
}

/// Teleoperation on the fake board: the hand sensor moves along a line with sideways tremor;
/// returns the tool's sideways (y) tremor after the first second (the fixture needs a few
/// dead-zone observations before it takes hold): the standard deviation of y, so an offset
/// left from before the fixture took hold does not count.
double teleopSideways(bool use_fixture, double& forward_m) {
  Harness h;
  h.start();
  if (use_fixture) {
    const auto m = testing::encodeModel(*testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}));
    EXPECT_EQ(upload(h, m, wire::crc32(m.data(), m.size())).result, apprentice_link_Result_RESULT_OK);
  }
  const apprentice_link_CommandAck* ack = startTeleop(h, use_fixture);
  EXPECT_EQ(ack->result, apprentice_link_Result_RESULT_OK) << ack->detail;
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_TELEOP);
  const Eigen::Vector3d start = h.fw->toolPose().translation();
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int i = 0; i < 3000; ++i) {  // 3 s: the hand moves +x at 0.1 m/s, +-4 mm in y at 1 Hz
    if (i % 33 == 0) {
      const double t = i * 1e-3;
      pushHand(h, Eigen::Vector3d(0.1 * t, 0.004 * sin(2 * M_PI * 1.0 * t), 0.0));
    }
    if (i % 50 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
    h.tick();
    const double dy = h.fw->toolPose().translation().y() - start.y();
    if (i >= 1000) {
      sum += dy;
      sum2 += dy * dy;
      ++n;
    }
  }
  forward_m = h.fw->toolPose().translation().x() - start.x();
  EXPECT_EQ(h.fw->faults(), 0u);
  if (use_fixture) {
    EXPECT_EQ(h.fw->fixture().state(), 0);
    EXPECT_GT(h.fw->fixture().fixturingFactor(), 0.6f);
  }
  const double mean = sum / n;
  return sqrt(sum2 / n - mean * mean);
}

TEST(Firmware, TeleoperationFollowsTheHandAndTheFixtureHoldsTheLine) {
  double fwd_free = 0, fwd_fixed = 0;
  const double free_y = teleopSideways(false, fwd_free);
  const double fixed_y = teleopSideways(true, fwd_fixed);
  EXPECT_NEAR(fwd_free, 0.3, 0.03);   // the tool moved with the hand
  EXPECT_NEAR(fwd_fixed, 0.3, 0.05);  // the fixture keeps the speed (eq. 2.2)
  EXPECT_GT(free_y, 0.0025);          // the tremor goes through without a fixture (RMS)
  EXPECT_LT(fixed_y, 0.75 * free_y);  // and is damped with one (k about 0.7 here)
}

/// fixture.per_sample picks when the firmware estimates the line state: 1 (default) at every
/// glove sample, the dead-zone step so far in between two steps; 0 only at the steps. The
/// hand moves +x 4 mm per sample (a 2 cm step every 5 samples), then +y.
TEST(Firmware, FixturePerSampleChoosesWhenTheStateIsEstimated) {
  for (const float per_sample : {1.0f, 0.0f}) {
    Harness h;
    h.init();
    h.hello();
    const auto m = testing::encodeModel(*testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}));
    ASSERT_EQ(upload(h, m, wire::crc32(m.data(), m.size())).result, apprentice_link_Result_RESULT_OK);
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_set_param_tag;
    strcpy(e.body.set_param.name, "fixture.per_sample");
    e.body.set_param.value = per_sample;
    const uint32_t seq = h.send(e);
    h.tick();
    ASSERT_EQ(h.ackFor(seq)->result, apprentice_link_Result_RESULT_OK);
    ASSERT_EQ(startTeleop(h, true)->result, apprentice_link_Result_RESULT_OK);
    int samples = 0, k_changes = 0, state_changes = 0;
    float k_last = h.fw->fixture().fixturingFactor();
    int state_last = h.fw->fixture().state();
    float k_min_after_turn = 1.0f;
    for (int i = 0; i < 60; ++i) {
      const Eigen::Vector3d p = i < 30 ? Eigen::Vector3d(0.004 * i, 0, 0) : Eigen::Vector3d(0.116, 0.004 * (i - 29), 0);
      pushHand(h, p);
      for (int t = 0; t < 33; ++t) {
        if (t % 20 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
        h.tick();
      }
      ++samples;
      const float k = h.fw->fixture().fixturingFactor();
      k_changes += k != k_last;
      state_changes += h.fw->fixture().state() != state_last;
      if (i >= 30) k_min_after_turn = std::min(k_min_after_turn, k);
      k_last = k;
      state_last = h.fw->fixture().state();
    }
    EXPECT_EQ(h.fw->faults(), 0u);
    EXPECT_EQ(h.fw->fixture().state(), 1) << per_sample;  // +y at the end either way
    if (per_sample == 1.0f) {
      EXPECT_GT(k_changes, samples * 3 / 4);  // k moves at (nearly) every sample
      EXPECT_LE(k_min_after_turn, 0.6f);      // and passes through doubt at the turn
    } else {
      EXPECT_LE(k_changes, samples / 5 + 2);  // only at the dead-zone steps
    }
  }
}

TEST(Firmware, TeleoperationHoldsAtTheEdgeOfTheReachInsteadOfFaulting) {
  // The hand keeps pushing the tool along +x and up, over the base into the singular region
  // where a small tool step takes a large joint step (as at the corner where the first
  // changed-workspace path faulted): the firmware slows down and holds there, never drives a
  // joint past its velocity limit, and follows the hand back out.
  Harness h;
  h.start();
  const apprentice_link_CommandAck* ack = startTeleop(h, false);
  ASSERT_EQ(ack->result, apprentice_link_Result_RESULT_OK) << ack->detail;
  const Eigen::Vector3d start = h.fw->toolPose().translation();
  const Eigen::Vector3d out = Eigen::Vector3d(1.0, 0.0, 0.4).normalized();
  double reach = 0.0, max_qd = 0.0;  // max_qd: largest |qd| / limit
  auto hand = [&](double t) {  // 12 s out at 0.15 m/s, then 3 s back
    return t < 12.0 ? out * (0.15 * t) : out * (0.15 * 12.0 - 0.15 * (t - 12.0));
  };
  for (int i = 0; i < 15000; ++i) {
    if (i % 33 == 0) pushHand(h, hand(i * 1e-3));
    if (i % 50 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
    h.tick();
    ASSERT_EQ(h.fw->faults(), 0u) << "fault at tick " << i;
    for (int j = 0; j < kJoints; ++j)
      max_qd = std::max(max_qd, std::fabs(h.board.arm.state.velocity_rad_s[j]) / h.board.arm.lim[j].velocity_max_rad_s);
    if (i == 11999) reach = (h.fw->toolPose().translation() - start).dot(out);
  }
  EXPECT_LT(reach, 0.15 * 12.0 - 0.2);  // it stopped well short of where the hand went
  EXPECT_GT(reach, 0.1);                // after following the hand for a while
  EXPECT_EQ(h.fw->motion(), apprentice_link_MotionState_MOTION_TELEOP);
  const double back = (h.fw->toolPose().translation() - start).dot(out);
  EXPECT_LT(back, reach - 0.2);  // and came back with the hand
  EXPECT_LT(max_qd, 1.0);        // every joint below its velocity limit
}

TEST(Firmware, SurvivesRandomAndCorruptedFramesAndCountsThem) {
  Harness h;
  h.start();
  std::mt19937 rng(42);
  for (int i = 0; i < 10000; ++i) {
    std::vector<uint8_t> junk(1 + rng() % 400);
    for (auto& b : junk) b = static_cast<uint8_t>(rng());
    junk.push_back(0x00);
    h.injectRaw(junk);
    if (i % 8 == 0) h.tick();
  }
  h.run(2000);
  const auto& c = h.fw->linkCounters();
  const uint32_t dropped = c.bad_crc + c.bad_cobs + c.oversize + c.truncated + c.decode_error + c.unknown_body;
  EXPECT_GE(dropped, 9000u);
  // The link still works afterwards.
  const uint32_t seq = h.simple(apprentice_link_Envelope_status_request_tag);
  h.run(2);
  const auto* st = h.last(apprentice_link_Envelope_status_tag);
  ASSERT_NE(st, nullptr);
  EXPECT_TRUE(st->body.status.handshaken);
  EXPECT_EQ(st->body.status.link.bad_crc, c.bad_crc);
  (void)seq;
  EXPECT_LT((h.jointPositions() - home()).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace apprentice::fw
