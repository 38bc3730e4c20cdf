#include "firmware/core/model_upload.h"

#include <string.h>

#include "wire/crc32.h"

namespace apprentice::fw {

namespace {
constexpr uint32_t kModelMagic = 0x4D444C31;  // "MDL1"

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

ModelUpload::ModelUpload(hal::NvStore& nv, size_t offset, size_t slot_bytes, VirtualFixture& fixture,
                         uint32_t fixture_schema_hash)
    : store_(nv, offset, slot_bytes, kModelMagic), fixture_(fixture), fixture_schema_hash_(fixture_schema_hash) {}

bool ModelUpload::loadFixture(bool pending) {
  uint32_t kind = 0;
  long len;
  if (pending) {
    if (store_.readPending(0, reinterpret_cast<uint8_t*>(&kind), 4) != hal::Status::kOk) return false;
    len = static_cast<long>(total_) + 4;
  } else {
    len = store_.find();
    if (len < 4 || store_.read(0, reinterpret_cast<uint8_t*>(&kind), 4) != hal::Status::kOk) return false;
  }
  if (kind != static_cast<uint32_t>(ModelKind::kFixture)) return false;
  StoreStream ss{&store_, pending, 4};
  pb_istream_t is{&readStore, &ss, static_cast<size_t>(len - 4), nullptr};
  return fixture_.load(is, fixture_schema_hash_) == hal::Status::kOk;
}

CommandResult ModelUpload::onChunk(const apprentice_link_ModelChunk& c) {
  if (c.offset == 0) {
    uploading_ = false;
    if (c.kind != static_cast<uint32_t>(ModelKind::kFixture))
      return refused(apprentice_link_Result_RESULT_INVALID, "unknown model kind (1 = fixture model)");
    if (c.total_size == 0 || c.total_size + 4 > store_.capacity())
      return refused(apprentice_link_Result_RESULT_INVALID, "model too large for the store");
    if (store_.begin(c.total_size + 4) != hal::Status::kOk)
      return refused(apprentice_link_Result_RESULT_STORAGE_ERROR, "cannot start model write");
    uint8_t kind[4];
    memcpy(kind, &c.kind, 4);
    store_.append(kind, 4);
    payload_crc_ = wire::crc32(kind, 4);
    running_crc_ = 0;
    uploading_ = true;
    kind_ = c.kind;
    total_ = c.total_size;
    crc_ = c.total_crc32;
    next_ = 0;
  }
  if (!uploading_ || c.offset != next_ || c.kind != kind_ || c.total_size != total_ || c.total_crc32 != crc_) {
    uploading_ = false;
    return refused(apprentice_link_Result_RESULT_INVALID, "chunk out of sequence: restart at offset 0");
  }
  if (c.data.size == 0 || c.offset + c.data.size > total_) {
    uploading_ = false;
    return refused(apprentice_link_Result_RESULT_INVALID, "chunk overruns total_size");
  }
  if (store_.append(c.data.bytes, c.data.size) != hal::Status::kOk) {
    uploading_ = false;
    return refused(apprentice_link_Result_RESULT_STORAGE_ERROR, "model store write failed");
  }
  running_crc_ = wire::crc32(c.data.bytes, c.data.size, running_crc_);
  payload_crc_ = wire::crc32(c.data.bytes, c.data.size, payload_crc_);
  next_ += c.data.size;
  if (next_ < total_) return accepted("chunk stored");
  uploading_ = false;
  if (running_crc_ != crc_)
    return refused(apprentice_link_Result_RESULT_INVALID, "model CRC mismatch: image corrupt, not stored");
  if (kind_ == static_cast<uint32_t>(ModelKind::kFixture) && !loadFixture(true)) {
    store_.abort();
    return refused(apprentice_link_Result_RESULT_INVALID,
                   "fixture model refused: not a FixtureModel of this schema, or out of bounds");
  }
  if (store_.commit(payload_crc_) != hal::Status::kOk)
    return refused(apprentice_link_Result_RESULT_STORAGE_ERROR, "model verify after write failed");
  return accepted("model stored");
}

}  // namespace apprentice::fw
