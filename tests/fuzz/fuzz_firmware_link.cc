// Fuzz target: the firmware behind its link, on the fake board. The input is a series of
// payloads (a length byte, then that many bytes), each sent as a well-formed frame (good COBS
// and CRC, so the bytes reach nanopb's decode and the firmware's command handling), with a few
// control ticks after each, after a Hello that opens the session. Whatever the peer sends,
// the firmware keeps ticking, the joints stay finite and within their limits (0.2 rad of
// stopping distance allowed),
// and it answers only with frames that decode.
#include <math.h>
#include <pb_decode.h>
#include <pb_encode.h>

#include <memory>

#include "firmware/core/firmware.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"
#include "tests/fuzz/fuzz_check.h"
#include "wire/frame.h"

namespace {

using namespace apprentice;

void sendPayload(hal::fake::FakeBoard& board, const uint8_t* p, size_t n) {
  uint8_t frame[wire::kMaxFrameSize];
  const size_t len = wire::encodeFrame(p, n, frame, sizeof(frame));
  if (len > 0) board.link.inject(frame, len);
}

/// Runs ticks and checks every frame the firmware writes.
void run(hal::fake::FakeBoard& board, fw::Firmware& firmware, wire::FrameDecoderN<4096>& from_fw, int ticks) {
  for (int t = 0; t < ticks; ++t) {
    firmware.tick();
    board.advance(1000);
    uint8_t buf[4096];
    size_t n;
    while ((n = board.link.drain(buf, sizeof(buf))) > 0) {
      for (size_t i = 0; i < n; ++i) {
        const wire::FrameEvent e = from_fw.push(buf[i]);
        FUZZ_CHECK(e == wire::FrameEvent::kNone || e == wire::FrameEvent::kFrame);
        if (e != wire::FrameEvent::kFrame) continue;
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        pb_istream_t in = pb_istream_from_buffer(from_fw.payload(), from_fw.size());
        FUZZ_CHECK(pb_decode(&in, apprentice_link_Envelope_fields, &env));
      }
    }
    for (int j = 0; j < 6; ++j) {
      const double q = board.arm.state.position_rad[j];
      FUZZ_CHECK(isfinite(q) && q >= board.arm.lim[j].position_min_rad - 0.2 &&
                 q <= board.arm.lim[j].position_max_rad + 0.2);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hal::fake::FakeBoard board;
  const double home[6] = {0, -1.571, 1.571, -1.571, -1.571, 0};
  for (int i = 0; i < 6; ++i) board.arm.state.position_rad[i] = home[i];
  for (int i = 0; i < 6; ++i) board.arm.lim[i] = {-6.28, 6.28, 3.15, i < 3 ? 150.0 : 28.0};
  board.arm.lim[2] = {-3.14, 3.14, 3.15, 150.0};
  auto firmware = std::make_unique<fw::Firmware>(board.hal(), fw::defaultFirmwareConfig());
  FUZZ_CHECK(firmware->init() == hal::Status::kOk);
  auto from_fw = std::make_unique<wire::FrameDecoderN<4096>>();
  // The session's Hello.
  apprentice_link_Envelope hello = apprentice_link_Envelope_init_zero;
  hello.seq = 1;
  hello.which_body = apprentice_link_Envelope_hello_tag;
  hello.body.hello.protocol_version = proto::kProtocolVersion;
  hello.body.hello.schema_hash = proto::kSchemaHash;
  uint8_t payload[wire::kMaxEnvelopeSize];
  pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
  FUZZ_CHECK(pb_encode(&os, apprentice_link_Envelope_fields, &hello));
  sendPayload(board, payload, os.bytes_written);
  run(board, *firmware, *from_fw, 2);
  FUZZ_CHECK(firmware->handshaken());
  size_t i = 0;
  while (i < size) {
    const size_t n = data[i++];
    const size_t take = n < size - i ? n : size - i;
    sendPayload(board, data + i, take);
    i += take;
    run(board, *firmware, *from_fw, 5);
  }
  run(board, *firmware, *from_fw, 20);
  return 0;
}
