// Micro-benchmarks of the link: CRC-32, COBS, whole-frame encode/decode with nanopb (the
// firmware's path) and libprotobuf (the host's), an endpoint round trip on the fake link,
// and Hello round trips over loopback TCP and a pty against an in-process responder.
//   ./build/tests/link/link_bench --benchmark_min_time=0.2
#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <pb_decode.h>
#include <pb_encode.h>

#include "wire/cobs.h"
#include "wire/crc32.h"
#include "firmware/link/endpoint.h"
#include "wire/frame.h"
#include "hal/fake/fake_hal.h"
#include "host/link/framing.h"
#include "host/link/link_client.h"
#include "proto/link.pb.h"
#include "proto/schema_hash.h"
#include "sim/link/open_firmware_link.h"

namespace apprentice::fw {
using namespace apprentice::wire;
namespace {

apprentice_link_Envelope telemetry() {
  apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
  env.seq = 123456;
  env.ack = 654;
  env.which_body = apprentice_link_Envelope_telemetry_tag;
  auto& t = env.body.telemetry;
  t.time_us = 1234567890;
  t.position_rad_count = t.velocity_rad_s_count = t.torque_nm_count = 6;
  for (int i = 0; i < 6; ++i) {
    t.position_rad[i] = 0.1f * float(i) - 0.3f;
    t.velocity_rad_s[i] = 0.01f * float(i);
    t.torque_nm[i] = 5.0f + float(i);
  }
  t.has_tool = true;
  t.tool = {0.4f, 0.1f, 0.3f, 1.0f, 0.0f, 0.0f, 0.0f};
  t.has_gripper = true;
  t.gripper = {0.05f, 10.0f, true, false};
  t.motion = apprentice_link_MotionState_MOTION_JOINT_MOVE;
  t.motion_seq = 77;
  return env;
}

std::vector<uint8_t> bytes(size_t n) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = uint8_t(i * 131 + 7);
  return v;
}

void BM_Crc32(benchmark::State& s) {
  auto v = bytes(size_t(s.range(0)));
  for (auto _ : s) benchmark::DoNotOptimize(crc32(v.data(), v.size()));
  s.SetBytesProcessed(int64_t(s.iterations()) * s.range(0));
}
BENCHMARK(BM_Crc32)->Arg(kMaxEnvelopeSize)->Arg(4096);

void BM_CobsEncode(benchmark::State& s) {
  auto v = bytes(kMaxEnvelopeSize);
  uint8_t out[kMaxFrameSize];
  for (auto _ : s) benchmark::DoNotOptimize(cobsEncode(v.data(), v.size(), out, sizeof(out)));
  s.SetBytesProcessed(int64_t(s.iterations()) * int64_t(v.size()));
}
BENCHMARK(BM_CobsEncode);

// nanopb encode + CRC + COBS of one control-rate Telemetry (the firmware's send path).
void BM_FirmwareEncodeTelemetryFrame(benchmark::State& s) {
  apprentice_link_Envelope env = telemetry();
  uint8_t payload[kMaxEnvelopeSize], frame[kMaxFrameSize];
  size_t n = 0;
  for (auto _ : s) {
    pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
    pb_encode(&os, apprentice_link_Envelope_fields, &env);
    n = encodeFrame(payload, os.bytes_written, frame, sizeof(frame));
    benchmark::DoNotOptimize(frame[0]);
  }
  s.counters["frame_bytes"] = double(n);
  s.SetItemsProcessed(int64_t(s.iterations()));
}
BENCHMARK(BM_FirmwareEncodeTelemetryFrame);

// Streaming decoder + nanopb decode of one Telemetry frame (the firmware's receive path).
void BM_FirmwareDecodeTelemetryFrame(benchmark::State& s) {
  apprentice_link_Envelope env = telemetry();
  uint8_t payload[kMaxEnvelopeSize], frame[kMaxFrameSize];
  pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
  pb_encode(&os, apprentice_link_Envelope_fields, &env);
  const size_t n = encodeFrame(payload, os.bytes_written, frame, sizeof(frame));
  FrameDecoder dec;
  apprentice_link_Envelope out;
  for (auto _ : s) {
    for (size_t i = 0; i < n; ++i)
      if (dec.push(frame[i]) == FrameEvent::kFrame) {
        pb_istream_t is = pb_istream_from_buffer(dec.payload(), dec.size());
        pb_decode(&is, apprentice_link_Envelope_fields, &out);
      }
    benchmark::DoNotOptimize(out.seq);
  }
  s.SetItemsProcessed(int64_t(s.iterations()));
}
BENCHMARK(BM_FirmwareDecodeTelemetryFrame);

// LinkEndpoint::send then a peer LinkEndpoint::poll through the fake byte link.
void BM_EndpointSendPollFake(benchmark::State& s) {
  hal::fake::FakeByteLink a_to_b;
  LinkEndpoint tx(a_to_b);
  hal::fake::FakeByteLink b_in;
  LinkEndpoint rx(b_in);
  uint8_t buf[kMaxFrameSize];
  apprentice_link_Envelope out;
  for (auto _ : s) {
    apprentice_link_Envelope env = telemetry();
    tx.send(env);
    size_t n = a_to_b.drain(buf, sizeof(buf));
    b_in.inject(buf, n);
    rx.poll(out);
    benchmark::DoNotOptimize(out.seq);
  }
  s.SetItemsProcessed(int64_t(s.iterations()));
}
BENCHMARK(BM_EndpointSendPollFake);

// The host's path: libprotobuf parse of a frame's payload after the shared decoder.
void BM_HostDecodeTelemetryFrame(benchmark::State& s) {
  link::Envelope env;
  env.set_seq(5);
  auto* t = env.mutable_telemetry();
  t->set_time_us(1234567890);
  for (int i = 0; i < 6; ++i) {
    t->add_position_rad(0.1f * float(i));
    t->add_velocity_rad_s(0.01f);
    t->add_torque_nm(5.0f);
  }
  const std::string frame = link::encodeFrame(env);
  FrameDecoder dec;
  link::Envelope out;
  for (auto _ : s) {
    for (char c : frame)
      if (dec.push(uint8_t(c)) == FrameEvent::kFrame)
        out.ParseFromArray(dec.payload(), int(dec.size()));
    benchmark::DoNotOptimize(out.seq());
  }
  s.SetItemsProcessed(int64_t(s.iterations()));
}
BENCHMARK(BM_HostDecodeTelemetryFrame);

// Hello round trip: LinkClient::hello() against a responder thread that polls a
// LinkEndpoint as fast as it can (so the figure is the transport's and the codecs', not a
// tick's). Arg 0: loopback TCP; 1: pty.
void BM_HelloRoundTrip(benchmark::State& s) {
  auto link = sim::openFirmwareLink(s.range(0) == 0 ? "tcp://127.0.0.1:0" : "serial:pty");
  std::atomic<bool> stop{false};
  std::thread responder([&] {
    LinkEndpoint ep(*link);
    apprentice_link_Envelope in;
    while (!stop) {
      bool any = false;
      while (ep.poll(in)) {
        any = true;
        if (in.which_body != apprentice_link_Envelope_hello_tag) continue;
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        env.which_body = apprentice_link_Envelope_hello_tag;
        env.body.hello.protocol_version = proto::kProtocolVersion;
        env.body.hello.schema_hash = proto::kSchemaHash;
        env.body.hello.accepted = true;
        std::strcpy(env.body.hello.board, "bench");
        ep.send(env);
      }
      if (!any) std::this_thread::yield();
    }
  });
  {
    link::LinkClientOptions opt;
    opt.heartbeat_period_s = 0;
    link::LinkClient client(opt);
    client.connect(link->url());
    for (auto _ : s) benchmark::DoNotOptimize(client.hello());
  }
  stop = true;
  responder.join();
  s.SetLabel(s.range(0) == 0 ? "tcp" : "pty");
}
BENCHMARK(BM_HelloRoundTrip)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace apprentice::fw

BENCHMARK_MAIN();
