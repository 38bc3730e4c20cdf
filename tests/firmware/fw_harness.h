// Test harness: the firmware on the fake board, with a host side that speaks real frames
// (nanopb encode + COBS/CRC framing) through the fake byte link. Gravity is emulated on the
// fake arm from the firmware's own model, so the servo has real work to do.
#pragma once
#include <pb_decode.h>
#include <pb_encode.h>

#include <functional>
#include <memory>
#include <vector>

#include "firmware/core/firmware.h"
#include "wire/frame.h"
#include "tests/firmware/host_peer.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"

#include <gtest/gtest.h>

namespace apprentice::fw::testing {

struct Harness : HostPeer {
  hal::fake::FakeBoard board;
  std::unique_ptr<Firmware> fw;
  bool emulate_gravity = true;

  explicit Harness(FirmwareConfig cfg = defaultFirmwareConfig()) {
    // Start at the home posture.
    const double home[6] = {0, -1.571, 1.571, -1.571, -1.571, 0};
    for (int i = 0; i < 6; ++i) board.arm.state.position_rad[i] = home[i];
    for (int i = 0; i < 6; ++i) board.arm.lim[i] = {-6.28, 6.28, 3.15, i < 3 ? 150.0 : 28.0};
    board.arm.lim[2] = {-3.14, 3.14, 3.15, 150.0};
    // Effective link inertias of a UR5-sized arm.
    for (int i = 0; i < 6; ++i) board.arm.inertia_kg_m2[i] = i < 3 ? 2.0 : 0.05;
    fw = std::make_unique<Firmware>(board.hal(), cfg);
  }

  void init() { ASSERT_EQ(fw->init(), hal::Status::kOk); }
  /// init() and a Hello the firmware accepts.
  void start() {
    init();
    hello();
    ASSERT_TRUE(fw->handshaken());
  }

  /// Sends one envelope as the host would; returns its seq.
  uint32_t send(apprentice_link_Envelope env) {
    const auto f = frame(env);
    board.link.inject(f.data(), f.size());
    return env.seq;
  }
  void injectRaw(const std::vector<uint8_t>& bytes) { board.link.inject(bytes.data(), bytes.size()); }

  /// One control tick of firmware plus 1 ms of fake physics.
  void tick() {
    if (emulate_gravity) {
      Vector6d q;
      for (int i = 0; i < 6; ++i) q[i] = board.arm.state.position_rad[i];
      const Vector6d g = gravityTorques(fw->model(), q);
      for (int i = 0; i < 6; ++i) board.arm.disturbance_nm[i] = -g[i];
    }
    fw->tick();
    board.advance(1000);
    drain();
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) tick();
  }
  bool runUntil(const std::function<bool()>& pred, int max_ticks) {
    return testing::runUntil(pred, max_ticks, [this] { tick(); });
  }

  void drain() {
    uint8_t buf[4096];
    size_t n;
    while ((n = board.link.drain(buf, sizeof(buf))) > 0) receive(buf, n);
  }

  void hello(uint32_t version = proto::kProtocolVersion, uint32_t hash = proto::kSchemaHash) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_hello_tag;
    e.body.hello.protocol_version = version;
    e.body.hello.schema_hash = hash;
    send(e);
    tick();
  }
  uint32_t jointMove(const Vector6d& q, float vel_scale = 0.0f) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_joint_move_tag;
    e.body.joint_move.position_rad_count = 6;
    for (int i = 0; i < 6; ++i) e.body.joint_move.position_rad[i] = static_cast<float>(q[i]);
    e.body.joint_move.max_velocity_scale = vel_scale;
    return send(e);
  }
  uint32_t cartesianMove(const Eigen::Isometry3d& T, float v = 0.0f) {
    return send(cartesianMoveEnvelope(T, v));
  }
  uint32_t simple(pb_size_t tag) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = tag;
    return send(e);
  }
  bool idle() const { return fw->motion() == apprentice_link_MotionState_MOTION_IDLE; }
  Vector6d jointPositions() const {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = board.arm.state.position_rad[i];
    return q;
  }
};

}  // namespace apprentice::fw::testing
