// The firmware on a fake board inside the Cortex-M7 test image, with a host side that speaks
// real frames through the fake byte link: tests/firmware/fw_harness.h without the heap. The
// fake devices live in the board's external memory; the Firmware in the image's static
// storage (.bss, the RAM it needs on a board), constructed anew for every test.
#pragma once
#include <pb_decode.h>
#include <pb_encode.h>
#include <stdint.h>
#include <string.h>

#include <new>

#include "firmware/boards/mps2_an500/board.h"
#include "firmware/core/arm_model.h"
#include "firmware/core/board_storage.h"
#include "firmware/core/firmware.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"
#include "wire/frame.h"

namespace apprentice::target_test {

using fw::Vector6d;

/// FakeBoard with buffers sized for the target: a link of 4 KiB each way (the tests drain it
/// every tick) and a store of the firmware's minimum size.
struct TestBoard {
  hal::fake::FakeClock clock;
  hal::fake::FakeArm arm;
  hal::fake::FakeGripper gripper;
  hal::fake::FakeGlove glove;
  hal::fake::FakeByteLinkT<4096> link;
  hal::fake::FakeNvStoreT<fw::StoreLayout::kMinimumSize> store;
  hal::Hal hal() { return hal::Hal{clock, link, store, {&arm, &gripper, &glove}, "fake"}; }
  void advance(uint64_t dt_us) {
    clock.now_us += dt_us;
    arm.step(dt_us * 1e-6);
    gripper.step(dt_us * 1e-6);
  }
};

/// Per-tick counts of the processor clock (25 MHz, mps2::cycles()) kept for a figure: one count is 40
/// instructions under qemu-system-arm -icount shift=0.
struct CycleSamples {
  static constexpr int kMax = 16384;
  uint32_t ticks[kMax];
  int n = 0;
  void add(uint32_t t) {
    if (n < kMax) ticks[n++] = t;
  }
};

struct Harness {
  TestBoard& board;
  fw::Firmware& fw;
  bool emulate_gravity = true;
  CycleSamples* samples = nullptr;  ///< when set, every tick's clock count goes there

  wire::FrameDecoder decoder;
  uint32_t host_seq = 0;
  static constexpr int kAcks = 64;
  apprentice_link_CommandAck acks[kAcks];
  int n_acks = 0;
  apprentice_link_Hello last_hello{};
  apprentice_link_Telemetry last_telemetry{};
  apprentice_link_Fault last_fault{};
  int hellos = 0, telemetries = 0, faults_received = 0;

  Harness(TestBoard& b, fw::Firmware& f) : board(b), fw(f) {}

  hal::Status init() { return fw.init(); }
  /// init() and a Hello the firmware accepts; false if it did not accept.
  bool start() {
    if (init() != hal::Status::kOk) return false;
    hello();
    return fw.handshaken();
  }

  uint32_t send(apprentice_link_Envelope env) {
    env.seq = ++host_seq;
    uint8_t payload[wire::kMaxEnvelopeSize], frame[wire::kMaxFrameSize];
    pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
    if (!pb_encode(&os, apprentice_link_Envelope_fields, &env)) return 0;
    board.link.inject(frame, wire::encodeFrame(payload, os.bytes_written, frame, sizeof(frame)));
    return env.seq;
  }

  /// One control tick of firmware plus 1 ms of fake physics.
  void tick() {
    if (emulate_gravity) {
      Vector6d q;
      for (int i = 0; i < 6; ++i) q[i] = board.arm.state.position_rad[i];
      const Vector6d g = fw::gravityTorques(fw.model(), q);
      for (int i = 0; i < 6; ++i) board.arm.disturbance_nm[i] = -g[i];
    }
    const uint32_t t0 = mps2::cycles();
    fw.tick();
    const uint32_t t1 = mps2::cycles();
    if (samples) samples->add(t1 - t0);
    board.advance(1000);
    drain();
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) tick();
  }
  /// Ticks with a heartbeat every 50 ms until the firmware is idle; false after max_ticks.
  bool runUntilIdle(int max_ticks) {
    for (int i = 0; i < max_ticks; ++i) {
      if (idle()) return true;
      if (fw.ticks() % 50 == 0) simple(apprentice_link_Envelope_heartbeat_tag);
      tick();
    }
    return idle();
  }

  void drain() {
    uint8_t buf[512];
    size_t n;
    while ((n = board.link.drain(buf, sizeof(buf))) > 0) receive(buf, n);
  }
  void receive(const uint8_t* buf, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      if (decoder.push(buf[i]) != wire::FrameEvent::kFrame) continue;
      apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
      pb_istream_t is = pb_istream_from_buffer(decoder.payload(), decoder.size());
      if (!pb_decode(&is, apprentice_link_Envelope_fields, &env)) continue;
      switch (env.which_body) {
        case apprentice_link_Envelope_command_ack_tag: acks[n_acks++ % kAcks] = env.body.command_ack; break;
        case apprentice_link_Envelope_hello_tag: last_hello = env.body.hello; ++hellos; break;
        case apprentice_link_Envelope_telemetry_tag: last_telemetry = env.body.telemetry; ++telemetries; break;
        case apprentice_link_Envelope_fault_tag: last_fault = env.body.fault; ++faults_received; break;
        default: break;
      }
    }
  }
  /// The CommandAck for seq among the last kAcks, or nullptr.
  const apprentice_link_CommandAck* ackFor(uint32_t seq) const {
    for (int i = 0; i < kAcks && i < n_acks; ++i)
      if (acks[i].command_seq == seq) return &acks[i];
    return nullptr;
  }
  /// The result of the ack for seq, kNoAck when none came.
  static constexpr int kNoAck = -1;
  int resultFor(uint32_t seq) const {
    const auto* a = ackFor(seq);
    return a ? static_cast<int>(a->result) : kNoAck;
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
  /// Uploads a model image in ModelChunks of `chunk` bytes, one tick each; the last ack's result.
  int upload(const uint8_t* image, size_t size, uint32_t crc, size_t chunk = 200) {
    int last = kNoAck;
    for (size_t off = 0; off < size; off += chunk) {
      apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
      e.which_body = apprentice_link_Envelope_model_chunk_tag;
      auto& c = e.body.model_chunk;
      c.kind = 1;
      c.total_size = static_cast<uint32_t>(size);
      c.total_crc32 = crc;
      c.offset = static_cast<uint32_t>(off);
      c.data.size = static_cast<pb_size_t>(size - off < chunk ? size - off : chunk);
      memcpy(c.data.bytes, image + off, c.data.size);
      const uint32_t seq = send(e);
      tick();
      last = resultFor(seq);
      if (last != apprentice_link_Result_RESULT_OK) break;
    }
    return last;
  }
  bool idle() const { return fw.motion() == apprentice_link_MotionState_MOTION_IDLE; }
  Vector6d jointPositions() const {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = board.arm.state.position_rad[i];
    return q;
  }
};

/// A new board at the home posture with fw_harness.h's limits and inertias, and a new
/// Firmware on it, in storage reused by every test.
Harness& freshHarness();

}  // namespace apprentice::target_test
