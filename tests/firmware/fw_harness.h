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
#include "firmware/link/frame.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"

#include <gtest/gtest.h>

namespace apprentice::fw::testing {

struct Harness {
  hal::fake::FakeBoard board;
  std::unique_ptr<Firmware> fw;
  FrameDecoder decoder;
  std::vector<apprentice_link_Envelope> received;
  uint32_t host_seq = 0;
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

  /// Sends one envelope as the host would; returns its seq.
  uint32_t send(apprentice_link_Envelope env) {
    env.seq = ++host_seq;
    uint8_t payload[kMaxEnvelopeSize];
    pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
    EXPECT_TRUE(pb_encode(&os, apprentice_link_Envelope_fields, &env));
    uint8_t frame[kMaxFrameSize];
    size_t n = encodeFrame(payload, os.bytes_written, frame, sizeof(frame));
    EXPECT_GT(n, 0u);
    board.link.inject(frame, n);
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
  /// Ticks until pred holds or max_ticks pass; returns whether it held.
  bool runUntil(const std::function<bool()>& pred, int max_ticks) {
    for (int i = 0; i < max_ticks; ++i) {
      if (pred()) return true;
      tick();
    }
    return pred();
  }

  void drain() {
    uint8_t buf[4096];
    size_t n;
    while ((n = board.link.drain(buf, sizeof(buf))) > 0) {
      for (size_t i = 0; i < n; ++i) {
        if (decoder.push(buf[i]) != FrameEvent::kFrame) continue;
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        pb_istream_t is = pb_istream_from_buffer(decoder.payload(), decoder.size());
        if (pb_decode(&is, apprentice_link_Envelope_fields, &env)) received.push_back(env);
      }
    }
  }

  /// The CommandAck for seq, if one arrived.
  const apprentice_link_CommandAck* ackFor(uint32_t seq) const {
    for (const auto& e : received)
      if (e.which_body == apprentice_link_Envelope_command_ack_tag && e.body.command_ack.command_seq == seq)
        return &e.body.command_ack;
    return nullptr;
  }
  const apprentice_link_Envelope* last(pb_size_t tag) const {
    for (auto it = received.rbegin(); it != received.rend(); ++it)
      if (it->which_body == tag) return &*it;
    return nullptr;
  }
  size_t count(pb_size_t tag) const {
    size_t n = 0;
    for (const auto& e : received) n += e.which_body == tag;
    return n;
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
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_cartesian_move_tag;
    const Eigen::Quaterniond q(T.linear());
    e.body.cartesian_move.has_target = true;
    e.body.cartesian_move.target = {float(T.translation().x()), float(T.translation().y()),
                                    float(T.translation().z()), float(q.w()), float(q.x()),
                                    float(q.y()), float(q.z())};
    e.body.cartesian_move.max_velocity_m_s = v;
    return send(e);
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
