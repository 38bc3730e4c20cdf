// The host's side of the firmware link for in-process tests: encodes envelopes as real
// frames (nanopb + COBS/CRC), decodes what the firmware sent, and finds acks and messages.
#pragma once
#include <gtest/gtest.h>
#include <pb_decode.h>
#include <pb_encode.h>

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "wire/frame.h"
#include "proto/link.npb.h"

namespace apprentice::fw::testing {

struct HostPeer {
  wire::FrameDecoder decoder;
  std::vector<apprentice_link_Envelope> received;
  uint32_t host_seq = 0;
  bool keep_telemetry = true;  ///< false: drop Telemetry (long runs at 1 kHz)

  /// The frame for env with the next host seq; sets env.seq.
  std::vector<uint8_t> frame(apprentice_link_Envelope& env) {
    env.seq = ++host_seq;
    uint8_t payload[wire::kMaxEnvelopeSize];
    pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
    EXPECT_TRUE(pb_encode(&os, apprentice_link_Envelope_fields, &env));
    std::vector<uint8_t> f(wire::kMaxFrameSize);
    f.resize(wire::encodeFrame(payload, os.bytes_written, f.data(), f.size()));
    EXPECT_GT(f.size(), 0u);
    return f;
  }
  /// Decodes bytes the firmware wrote.
  void receive(const uint8_t* buf, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      if (decoder.push(buf[i]) != wire::FrameEvent::kFrame) continue;
      apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
      pb_istream_t is = pb_istream_from_buffer(decoder.payload(), decoder.size());
      if (!pb_decode(&is, apprentice_link_Envelope_fields, &env)) continue;
      if (keep_telemetry || env.which_body != apprentice_link_Envelope_telemetry_tag) received.push_back(env);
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
};

/// A CartesianMove to tool pose T at speed v (0 = firmware default).
inline apprentice_link_Envelope cartesianMoveEnvelope(const Eigen::Isometry3d& T, float v = 0.0f) {
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_cartesian_move_tag;
  const Eigen::Quaterniond q(T.linear());
  e.body.cartesian_move.has_target = true;
  e.body.cartesian_move.target = {float(T.translation().x()), float(T.translation().y()),
                                  float(T.translation().z()), float(q.w()), float(q.x()),
                                  float(q.y()), float(q.z())};
  e.body.cartesian_move.max_velocity_m_s = v;
  return e;
}

/// Sends Teleop enable (with the uploaded fixture when use_fixture) and returns its ack (nullptr
/// when none came within the tick), on any harness with send(), tick() and ackFor().
template <class Harness>
const apprentice_link_CommandAck* startTeleop(Harness& h, bool use_fixture) {
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_teleop_tag;
  e.body.teleop.enable = true;
  e.body.teleop.use_fixture = use_fixture;
  const uint32_t seq = h.send(e);
  h.tick();
  return h.ackFor(seq);
}

/// Runs tick() until pred holds or max_ticks pass; returns whether it held.
template <typename Tick>
bool runUntil(const std::function<bool()>& pred, int max_ticks, Tick&& tick) {
  for (int i = 0; i < max_ticks; ++i) {
    if (pred()) return true;
    tick();
  }
  return pred();
}

}  // namespace apprentice::fw::testing
