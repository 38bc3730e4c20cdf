// The firmware on the simulated board in one process: Firmware + SimWorld in lockstep, with a
// host side that speaks real frames through a fake byte link (no sockets, no threads), so
// closed-loop behaviour on the Simbody arm is tested deterministically in firmware time.
#pragma once
#include <gtest/gtest.h>
#include <pb_decode.h>
#include <pb_encode.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

#include "firmware/core/firmware.h"
#include "wire/frame.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"
#include "tests/firmware/host_peer.h"
#include "sim/board/sim_board.h"

namespace apprentice::hil {

struct SimHarness : fw::testing::HostPeer {
  sim::SimWorld world;
  std::string store_path;
  std::unique_ptr<sim::SimBoard> board;
  hal::fake::FakeByteLink link;
  std::unique_ptr<fw::Firmware> fw;
  uint64_t heartbeat_every_ticks = 50;

  explicit SimHarness(const sim::Scene& scene = sim::defaultScene()) {
    world.loadScene(scene);
    char tmpl[] = "/tmp/apprentice-hil-nv-XXXXXX";
    int fd = mkstemp(tmpl);
    close(fd);
    unlink(tmpl);
    store_path = tmpl;
    sim::SimBoardOptions o;
    o.nv_store_path = store_path;
    o.nv_store_size = fw::StoreLayout::kMinimumSize;
    board = std::make_unique<sim::SimBoard>(world, o);
    fw = std::make_unique<fw::Firmware>(board->hal(link), fw::defaultFirmwareConfig());
    EXPECT_EQ(fw->init(), hal::Status::kOk);
    keep_telemetry = false;
  }
  ~SimHarness() { unlink(store_path.c_str()); }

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
    fw->tick();
    world.step();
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
