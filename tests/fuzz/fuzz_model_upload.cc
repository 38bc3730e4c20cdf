// Fuzz target: a model upload in chunks (firmware/core/model_upload.h) on the fake flash, with
// power cuts and power cycles between the chunks. The input is an image (2-byte length, then
// its bytes; the seeds hold a trained fixture model) and a series of two-byte operations: the
// next chunk of the image, a chunk at a wrong offset, with a wrong total CRC, of a wrong kind,
// with a flipped byte, a restart at offset 0, a power cut after n more programmed bytes, a
// power cycle. What must hold:
//   - a model is committed (the generation goes up, by one) exactly when the firmware answers
//     "model stored", and only for a whole upload whose bytes have the CRC it claimed;
//   - after any power cycle the firmware loads the last committed model (the same number of
//     states as that image decodes to) or, before the first commit, none: a half-written or
//     refused upload never replaces it.
#include <string.h>

#include <vector>

#include "firmware/core/firmware.h"
#include "firmware/core/model_upload.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"
#include "tests/fuzz/fuzz_check.h"
#include "wire/crc32.h"

namespace {

using apprentice::fw::ModelKind;
using apprentice::fw::ModelUpload;
using apprentice::fw::StoreLayout;
using apprentice::fw::VirtualFixture;
constexpr uint32_t kSchema = apprentice::proto::kFixtureSchemaHash;
constexpr uint32_t kFixtureKind = static_cast<uint32_t>(ModelKind::kFixture);

/// The number of states image decodes to as a fixture model, or -1 when it does not decode.
int statesOf(const std::vector<uint8_t>& image) {
  static VirtualFixture check;  // large: not on the stack
  pb_istream_t in = pb_istream_from_buffer(image.data(), image.size());
  if (check.load(in, kSchema) != apprentice::hal::Status::kOk) return -1;
  return check.states();
}

struct Board {
  apprentice::hal::fake::FakeNvStore nv;
  VirtualFixture fixture;
  VirtualFixture rebooted;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Board* board = new Board;  // 256 KiB of flash and two fixtures: once, then wiped
  memset(board->nv.mem, 0xFF, sizeof(board->nv.mem));
  board->nv.cut_after_bytes = -1;
  if (size < 2) return 0;
  size_t image_size = data[0] | size_t(data[1]) << 8;
  if (image_size > size - 2) image_size = size - 2;
  const std::vector<uint8_t> image(data + 2, data + 2 + image_size);
  const uint8_t* op = data + 2 + image_size;
  const uint8_t* end = data + size;
  if (image.empty()) return 0;
  const uint32_t crc = apprentice::wire::crc32(image.data(), image.size());

  auto* upload = new ModelUpload(board->nv, StoreLayout::kModelOffset, StoreLayout::kModelSlot,
                                 board->fixture, kSchema);
  upload->loadStored();
  uint32_t generation = 0;
  int committed_states = -1;       // of the last committed image
  std::vector<uint8_t> sent;       // the bytes of the upload under way, as the firmware took them
  uint32_t sent_crc_claimed = 0, sent_total = 0;
  size_t next = 0;                 // where the next in-sequence chunk starts
  for (; op + 1 < end; op += 2) {
    const uint8_t kind = op[0] % 8, n = op[1];
    if (kind == 6) {  // a power cut after n more programmed bytes (the next operations fail)
      board->nv.cut_after_bytes = n;
      continue;
    }
    if (kind == 7) {  // a power cycle: power back, a new firmware loads what is stored
      board->nv.cut_after_bytes = -1;
      delete upload;
      upload = new ModelUpload(board->nv, StoreLayout::kModelOffset, StoreLayout::kModelSlot,
                               board->rebooted, kSchema);
      const bool loaded = upload->loadStored();
      FUZZ_CHECK(loaded == (generation > 0));
      FUZZ_CHECK(upload->generation() == generation);
      if (loaded) FUZZ_CHECK(board->rebooted.states() == committed_states);
      sent.clear();
      next = 0;
      continue;
    }
    if (kind == 5) {  // the host starts again
      next = 0;
      continue;
    }
    apprentice_link_ModelChunk c = apprentice_link_ModelChunk_init_zero;
    c.kind = kFixtureKind;
    c.total_size = static_cast<uint32_t>(image.size());
    c.total_crc32 = crc;
    c.offset = static_cast<uint32_t>(next);
    size_t len = n % 256 + 1;
    if (next >= image.size()) next = 0, c.offset = 0;
    if (len > image.size() - next) len = image.size() - next;
    memcpy(c.data.bytes, image.data() + next, len);
    c.data.size = static_cast<pb_size_t>(len);
    if (kind == 1) c.offset = static_cast<uint32_t>(next + n - 128);  // out of sequence
    if (kind == 2) c.total_crc32 = crc ^ (1u + n);                    // claims another image
    if (kind == 3) c.kind = n;                                        // an unknown kind
    if (kind == 4) c.data.bytes[n % len] ^= 0x5A;                     // a corrupt byte

    const apprentice::fw::CommandResult r = upload->onChunk(c);
    const bool ok = r.result == apprentice_link_Result_RESULT_OK;
    if (c.offset == 0 && c.kind == kFixtureKind) {
      sent.clear();
      sent_crc_claimed = c.total_crc32;
      sent_total = c.total_size;
    }
    if (ok) {
      sent.insert(sent.end(), c.data.bytes, c.data.bytes + c.data.size);
      next = c.offset + c.data.size;
    }
    const uint32_t now = upload->generation();
    const bool stored = ok && strcmp(r.detail, "model stored") == 0;
    FUZZ_CHECK(now == generation + (stored ? 1 : 0));
    if (stored) {
      FUZZ_CHECK(sent.size() == sent_total);
      FUZZ_CHECK(apprentice::wire::crc32(sent.data(), sent.size()) == sent_crc_claimed);
      committed_states = statesOf(sent);
      FUZZ_CHECK(committed_states > 0);
      generation = now;
      next = 0;
    }
  }
  delete upload;
  return 0;
}
