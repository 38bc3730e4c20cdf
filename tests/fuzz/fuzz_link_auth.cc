// Fuzz target: the firmware behind an authenticated link, on the fake board. After a keyed
// handshake the input is a series of chunks (a mode byte, a length byte, that many bytes):
// mode % 4 == 0 seals the bytes as an envelope under the session key (they reach nanopb and
// the command handling), 1 sends them as a plain payload, 2 as a payload claiming to be
// authenticated (marker, key id, tag all from the input), 3 sends the previous frame again.
// Invariants: nothing but a frame sealed with the key is ever taken (frames_ok grows only for
// mode 0, and at most by one per chunk); a replayed frame is never taken; every frame the
// firmware writes is either sealed under the session key or a plain refusal, and decodes.
#include <pb_decode.h>
#include <pb_encode.h>
#include <string.h>

#include <memory>
#include <vector>

#include "firmware/core/firmware.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"
#include "tests/fuzz/fuzz_check.h"
#include "wire/frame.h"
#include "wire/link_auth.h"

namespace {

using namespace apprentice;

const uint8_t kKey[32] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                          17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32};

struct Host {
  wire::LinkKeys keys;
  uint8_t nonce[wire::kNonceSize] = {9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9};
  wire::FrameDecoderN<4096> from_fw;
  std::vector<uint8_t> last_frame;

  void inject(hal::fake::FakeBoard& board, const uint8_t* payload, size_t n) {
    uint8_t frame[wire::kMaxAuthFrameSize];
    const size_t len = wire::encodeFrame(payload, n, frame, sizeof(frame));
    if (len == 0) return;
    board.link.inject(frame, len);
    last_frame.assign(frame, frame + len);
  }
  void seal(hal::fake::FakeBoard& board, wire::KeyId id, const uint8_t* env, size_t n) {
    uint8_t sealed[wire::kMaxLinkPayload];
    const size_t len = keys.seal(id, wire::Direction::kHostToFirmware, env, n, sealed, sizeof(sealed));
    if (len > 0) inject(board, sealed, len);
  }
  /// Checks every frame the firmware wrote; a Hello under the session key starts it here.
  void drain(hal::fake::FakeBoard& board) {
    uint8_t buf[4096];
    size_t n;
    while ((n = board.link.drain(buf, sizeof(buf))) > 0) {
      for (size_t i = 0; i < n; ++i) {
        const wire::FrameEvent e = from_fw.push(buf[i]);
        FUZZ_CHECK(e == wire::FrameEvent::kNone || e == wire::FrameEvent::kFrame);
        if (e != wire::FrameEvent::kFrame) continue;
        const uint8_t* p = from_fw.payload();
        size_t pn = from_fw.size();
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        if (!wire::isAuthenticated(p, pn)) {
          pb_istream_t in = pb_istream_from_buffer(p, pn);
          FUZZ_CHECK(pb_decode(&in, apprentice_link_Envelope_fields, &env));
          FUZZ_CHECK(env.which_body == apprentice_link_Envelope_hello_tag && !env.body.hello.accepted);
          continue;
        }
        FUZZ_CHECK(pn >= wire::kAuthOverhead);
        pb_istream_t peek = pb_istream_from_buffer(p + 2, pn - wire::kAuthOverhead);
        FUZZ_CHECK(pb_decode(&peek, apprentice_link_Envelope_fields, &env));
        if (env.which_body == apprentice_link_Envelope_hello_tag && env.body.hello.nonce.size == wire::kNonceSize)
          keys.startSession(nonce, env.body.hello.nonce.bytes);
        wire::KeyId id{};
        FUZZ_CHECK(keys.open(wire::Direction::kFirmwareToHost, p, pn, &p, &pn, &id) == wire::AuthResult::kOk);
        FUZZ_CHECK(id == wire::KeyId::kSession);
      }
    }
  }
};

void run(hal::fake::FakeBoard& board, fw::Firmware& firmware, Host& host, int ticks) {
  for (int t = 0; t < ticks; ++t) {
    firmware.tick();
    board.advance(1000);
    host.drain(board);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hal::fake::FakeBoard board;
  const double home[6] = {0, -1.571, 1.571, -1.571, -1.571, 0};
  for (int i = 0; i < 6; ++i) board.arm.state.position_rad[i] = home[i];
  fw::FirmwareConfig config = fw::defaultFirmwareConfig();
  memcpy(config.link_key, kKey, sizeof(kKey));
  config.link_key_size = sizeof(kKey);
  auto firmware = std::make_unique<fw::Firmware>(board.hal(), config);
  FUZZ_CHECK(firmware->init() == hal::Status::kOk);
  auto host = std::make_unique<Host>();
  FUZZ_CHECK(host->keys.setPsk(kKey, sizeof(kKey)));
  apprentice_link_Envelope hello = apprentice_link_Envelope_init_zero;
  hello.seq = 1;
  hello.which_body = apprentice_link_Envelope_hello_tag;
  hello.body.hello.protocol_version = proto::kProtocolVersion;
  hello.body.hello.schema_hash = proto::kSchemaHash;
  hello.body.hello.nonce.size = wire::kNonceSize;
  memcpy(hello.body.hello.nonce.bytes, host->nonce, wire::kNonceSize);
  uint8_t payload[wire::kMaxEnvelopeSize];
  pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
  FUZZ_CHECK(pb_encode(&os, apprentice_link_Envelope_fields, &hello));
  host->seal(board, wire::KeyId::kHello, payload, os.bytes_written);
  run(board, *firmware, *host, 2);
  FUZZ_CHECK(firmware->handshaken() && host->keys.hasSession());
  // Mode 3 replays what the input sent; the Hello's own repeat is answered by design (the
  // same nonce keeps the same session) and is not what this target asks about.
  host->last_frame.clear();
  size_t i = 0;
  while (i + 1 < size) {
    const uint8_t mode = data[i++] % 4;
    const size_t n = data[i++];
    const size_t take = n < size - i ? n : size - i;
    const uint32_t ok_before = firmware->linkCounters().frames_ok;
    switch (mode) {
      case 0: {
        // A Hello among them brings a host nonce of its own: the session it starts uses it.
        apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
        pb_istream_t in = pb_istream_from_buffer(data + i, take);
        if (pb_decode(&in, apprentice_link_Envelope_fields, &env) &&
            env.which_body == apprentice_link_Envelope_hello_tag && env.body.hello.nonce.size == wire::kNonceSize)
          memcpy(host->nonce, env.body.hello.nonce.bytes, wire::kNonceSize);
        host->seal(board, wire::KeyId::kSession, data + i, take);
        break;
      }
      case 1: host->inject(board, data + i, take); break;
      case 2: {
        uint8_t p[wire::kMaxLinkPayload];
        const size_t len = take + 1 < sizeof(p) ? take + 1 : sizeof(p);
        p[0] = wire::kAuthMarker;
        if (len > 1) memcpy(p + 1, data + i, len - 1);
        host->inject(board, p, len);
        break;
      }
      default: {
        const std::vector<uint8_t> again = host->last_frame;
        board.link.inject(again.data(), again.size());
        break;
      }
    }
    i += take;
    run(board, *firmware, *host, 3);
    const uint32_t taken = firmware->linkCounters().frames_ok - ok_before;
    FUZZ_CHECK(taken <= (mode == 0 ? 1u : 0u));
  }
  run(board, *firmware, *host, 10);
  return 0;
}
