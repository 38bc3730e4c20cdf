// Firmware: model upload in checked chunks (DESIGN.md "The link") and loading the stored
// virtual-fixture model.
#include <math.h>
#include <string.h>

#include "firmware/core/firmware.h"
#include "wire/crc32.h"

namespace apprentice::fw {

namespace {
/// nanopb input stream over a record of a DualSlotStore (committed or being written),
/// starting after the 4-byte model-kind prefix.
struct StoreStream {
  DualSlotStore* store;
  bool pending;
  size_t offset;
};
bool readStore(pb_istream_t* stream, pb_byte_t* buf, size_t count) {
  auto* s = static_cast<StoreStream*>(stream->state);
  const hal::Status st = s->pending ? s->store->readPending(s->offset, buf, count)
                                    : s->store->read(s->offset, buf, count);
  s->offset += count;
  return st == hal::Status::kOk;
}
}  // namespace

bool Firmware::loadStoredFixture(bool pending) {
  uint32_t kind = 0;
  long len;
  if (pending) {
    if (model_store_.readPending(0, reinterpret_cast<uint8_t*>(&kind), 4) != hal::Status::kOk) return false;
    len = static_cast<long>(upload_total_) + 4;
  } else {
    len = model_store_.find();
    if (len < 4 || model_store_.read(0, reinterpret_cast<uint8_t*>(&kind), 4) != hal::Status::kOk) return false;
  }
  if (kind != static_cast<uint32_t>(ModelKind::kFixture)) return false;
  StoreStream ss{&model_store_, pending, 4};
  pb_istream_t is{&readStore, &ss, static_cast<size_t>(len - 4), nullptr};
  return fixture_.load(is, config_.fixture_schema_hash) == hal::Status::kOk;
}

// ---- model upload -----------------------------------------------------------------------

void Firmware::onModelChunk(uint32_t seq, const apprentice_link_ModelChunk& c) {
  if (c.offset == 0) {
    uploading_ = false;
    if (c.kind != static_cast<uint32_t>(ModelKind::kFixture)) {
      ack(seq, apprentice_link_Result_RESULT_INVALID, "unknown model kind (1 = fixture model)");
      return;
    }
    if (c.total_size == 0 || c.total_size + 4 > model_store_.capacity()) {
      ack(seq, apprentice_link_Result_RESULT_INVALID, "model too large for the store");
      return;
    }
    if (model_store_.begin(c.total_size + 4) != hal::Status::kOk) {
      ack(seq, apprentice_link_Result_RESULT_STORAGE_ERROR, "cannot start model write");
      return;
    }
    uint8_t kind[4];
    memcpy(kind, &c.kind, 4);
    model_store_.append(kind, 4);
    upload_payload_crc_ = wire::crc32(kind, 4);
    upload_running_crc_ = 0;
    uploading_ = true;
    upload_kind_ = c.kind;
    upload_total_ = c.total_size;
    upload_crc_ = c.total_crc32;
    upload_next_ = 0;
  }
  if (!uploading_ || c.offset != upload_next_ || c.kind != upload_kind_ ||
      c.total_size != upload_total_ || c.total_crc32 != upload_crc_) {
    uploading_ = false;
    ack(seq, apprentice_link_Result_RESULT_INVALID, "chunk out of sequence: restart at offset 0");
    return;
  }
  if (c.data.size == 0 || c.offset + c.data.size > upload_total_) {
    uploading_ = false;
    ack(seq, apprentice_link_Result_RESULT_INVALID, "chunk overruns total_size");
    return;
  }
  if (model_store_.append(c.data.bytes, c.data.size) != hal::Status::kOk) {
    uploading_ = false;
    ack(seq, apprentice_link_Result_RESULT_STORAGE_ERROR, "model store write failed");
    return;
  }
  upload_running_crc_ = wire::crc32(c.data.bytes, c.data.size, upload_running_crc_);
  upload_payload_crc_ = wire::crc32(c.data.bytes, c.data.size, upload_payload_crc_);
  upload_next_ += c.data.size;
  if (upload_next_ < upload_total_) {
    ack(seq, apprentice_link_Result_RESULT_OK, "chunk stored");
    return;
  }
  uploading_ = false;
  if (upload_running_crc_ != upload_crc_) {
    ack(seq, apprentice_link_Result_RESULT_INVALID, "model CRC mismatch: image corrupt, not stored");
    return;
  }
  if (upload_kind_ == static_cast<uint32_t>(ModelKind::kFixture) && !loadStoredFixture(true)) {
    model_store_.abort();
    ack(seq, apprentice_link_Result_RESULT_INVALID,
        "fixture model refused: not a FixtureModel of this schema, or out of bounds");
    return;
  }
  if (model_store_.commit(upload_payload_crc_) != hal::Status::kOk) {
    ack(seq, apprentice_link_Result_RESULT_STORAGE_ERROR, "model verify after write failed");
    return;
  }
  ack(seq, apprentice_link_Result_RESULT_OK, "model stored");
}

}  // namespace apprentice::fw
