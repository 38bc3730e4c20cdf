// The firmware on the simulated board in one process: the production SimulatedBoard (world,
// clock, devices, store, firmware) in lockstep, with a host side that speaks real frames
// through an in-memory byte link (no sockets, no threads), so closed-loop behaviour on the
// Simbody arm is tested deterministically in firmware time.
#pragma once
#include <gtest/gtest.h>
#include <pb_decode.h>
#include <pb_encode.h>

#include <functional>

#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"
#include "sim/board/simulated_board.h"
#include "tests/firmware/host_peer.h"
#include "wire/frame.h"

namespace apprentice::hil {

inline sim::BoardOptions boardOptions(const sim::Scene& scene) {
  sim::BoardOptions o;
  o.scene = scene;
  return o;
}

struct SimHarness : fw::testing::HostPeer {
  hal::fake::FakeByteLink link;
  sim::SimulatedBoard board;
  sim::SimWorld& world;
  fw::Firmware* fw;
  uint64_t heartbeat_every_ticks = 50;

  explicit SimHarness(const sim::Scene& scene = sim::defaultScene()) : SimHarness(boardOptions(scene)) {}
  explicit SimHarness(const sim::BoardOptions& options)
      : board(link, options), world(board.world()), fw(&board.firmware()) {
    keep_telemetry = false;
  }

  uint32_t send(apprentice_link_Envelope env) {
    const auto f = frame(env);
    link.inject(f.data(), f.size());
    return env.seq;
  }
  void tick() {
    if (heartbeat_every_ticks && fw->ticks() % heartbeat_every_ticks == 0) {
      apprentice_link_Envelope hb = apprentice_link_Envelope_init_zero;
      hb.which_body = apprentice_link_Envelope_heartbeat_tag;
      send(hb);
    }
    board.tick();
    uint8_t buf[4096];
    size_t n;
    while ((n = link.drain(buf, sizeof(buf))) > 0) receive(buf, n);
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) tick();
  }
  bool runUntil(const std::function<bool()>& pred, int max_ticks) {
    return fw::testing::runUntil(pred, max_ticks, [this] { tick(); });
  }
  void hello() {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_hello_tag;
    e.body.hello.protocol_version = proto::kProtocolVersion;
    e.body.hello.schema_hash = proto::kSchemaHash;
    send(e);
    tick();
    ASSERT_TRUE(fw->handshaken());
  }
  /// Sends a command, checks it was accepted and waits until the motion or gripper settles.
  void command(apprentice_link_Envelope e, int max_ticks = 20000) {
    const uint32_t seq = send(e);
    tick();
    ASSERT_NE(ackFor(seq), nullptr);
    ASSERT_EQ(ackFor(seq)->result, apprentice_link_Result_RESULT_OK) << ackFor(seq)->detail;
    const bool gripper = e.which_body == apprentice_link_Envelope_gripper_tag;
    ASSERT_TRUE(runUntil([&] {
      return gripper ? !fw->gripper().moving() : fw->motion() == apprentice_link_MotionState_MOTION_IDLE;
    }, max_ticks)) << "command did not finish; motion " << fw->motion() << " faults " << fw->faults();
    ASSERT_EQ(fw->faults(), 0u);
  }
  void moveTool(const Eigen::Isometry3d& T, float v = 0.0f) {
    command(fw::testing::cartesianMoveEnvelope(T, v));
  }
  void grip(apprentice_link_GripperCommand_Mode mode, float width = 0.0f, float force = 0.0f) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_gripper_tag;
    e.body.gripper.mode = mode;
    e.body.gripper.width_m = width;
    e.body.gripper.force_n = force;
    command(e);
  }
};

}  // namespace apprentice::hil
