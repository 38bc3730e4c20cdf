#include "firmware/core/dual_slot_store.h"

#include <string.h>

#include "wire/crc32.h"

namespace apprentice::fw {

using hal::Status;

DualSlotStore::DualSlotStore(hal::NvStore& nv, size_t region_offset, size_t slot_bytes,
                             uint32_t magic)
    : nv_(nv), region_(region_offset), slot_bytes_(slot_bytes), magic_(magic) {}

bool DualSlotStore::usable() const {
  return slot_bytes_ > kHeaderBytes && slot_bytes_ % nv_.sectorSize() == 0 &&
         region_ % nv_.sectorSize() == 0 && region_ + 2 * slot_bytes_ <= nv_.size();
}

bool DualSlotStore::readHeader(int slot, Header& h) {
  uint8_t raw[kHeaderBytes];
  if (nv_.read(slotOffset(slot), raw, sizeof(raw)) != Status::kOk) return false;
  memcpy(&h, raw, sizeof(h));
  return h.magic == magic_;
}

bool DualSlotStore::slotValid(int slot, Header& h) {
  if (!readHeader(slot, h) || h.length > capacity()) return false;
  // CRC over the payload, then over the header's generation and length.
  uint8_t buf[128];
  uint32_t crc = 0;
  size_t done = 0;
  while (done < h.length) {
    size_t n = h.length - done < sizeof(buf) ? h.length - done : sizeof(buf);
    if (nv_.read(slotOffset(slot) + kHeaderBytes + done, buf, n) != Status::kOk) return false;
    crc = wire::crc32(buf, n, crc);
    done += n;
  }
  crc = wire::crc32(reinterpret_cast<const uint8_t*>(&h.generation), 8, crc);
  return crc == h.crc;
}

long DualSlotStore::find(uint32_t* generation) {
  if (!usable()) return -1;
  Header h[2];
  bool ok[2] = {slotValid(0, h[0]), slotValid(1, h[1])};
  newest_ = -1;
  if (ok[0] && ok[1]) newest_ = (int32_t)(h[1].generation - h[0].generation) > 0 ? 1 : 0;
  else if (ok[0]) newest_ = 0;
  else if (ok[1]) newest_ = 1;
  if (newest_ < 0) {
    generation_ = 0;
    return -1;
  }
  generation_ = h[newest_].generation;
  if (generation) *generation = generation_;
  return static_cast<long>(h[newest_].length);
}

Status DualSlotStore::read(size_t offset, uint8_t* buf, size_t n) {
  long len = find();
  if (len < 0) return Status::kNoData;
  if (offset + n > static_cast<size_t>(len)) return Status::kInvalid;
  return nv_.read(slotOffset(newest_) + kHeaderBytes + offset, buf, n);
}

Status DualSlotStore::begin(size_t total_len) {
  if (!usable()) return Status::kNotSupported;
  if (total_len > capacity()) return Status::kInvalid;
  find();
  target_ = newest_ == 0 ? 1 : 0;
  total_ = total_len;
  written_ = 0;
  // The header sector goes first, so the old header of this slot is gone before any byte of
  // the new payload lands (a half-written slot can never look valid).
  if (nv_.eraseSector(slotOffset(target_)) != Status::kOk) {
    target_ = -1;
    return Status::kError;
  }
  erased_until_ = nv_.sectorSize();
  return Status::kOk;
}

Status DualSlotStore::append(const uint8_t* buf, size_t n) {
  if (target_ < 0) return Status::kInvalid;
  if (written_ + n > total_) return Status::kInvalid;
  const size_t start = kHeaderBytes + written_;
  while (erased_until_ < start + n) {
    if (nv_.eraseSector(slotOffset(target_) + erased_until_) != Status::kOk) return Status::kError;
    erased_until_ += nv_.sectorSize();
  }
  Status s = nv_.write(slotOffset(target_) + start, buf, n);
  if (s != Status::kOk) return s;
  written_ += n;
  return Status::kOk;
}

Status DualSlotStore::commit(uint32_t expected_crc) {
  if (target_ < 0 || written_ != total_) return Status::kInvalid;
  uint8_t buf[128];
  uint32_t crc = 0;
  size_t done = 0;
  while (done < total_) {
    size_t n = total_ - done < sizeof(buf) ? total_ - done : sizeof(buf);
    if (nv_.read(slotOffset(target_) + kHeaderBytes + done, buf, n) != Status::kOk)
      return Status::kError;
    crc = wire::crc32(buf, n, crc);
    done += n;
  }
  if (crc != expected_crc) {
    target_ = -1;
    return Status::kInvalid;
  }
  Header h{magic_, generation_ + 1, static_cast<uint32_t>(total_), 0};
  h.crc = wire::crc32(reinterpret_cast<const uint8_t*>(&h.generation), 8, crc);
  uint8_t raw[kHeaderBytes];
  memcpy(raw, &h, sizeof(h));
  Status s = nv_.write(slotOffset(target_), raw, sizeof(raw));
  target_ = -1;
  if (s != Status::kOk) return s;
  return find() >= 0 ? Status::kOk : Status::kError;
}

Status DualSlotStore::readPending(size_t offset, uint8_t* buf, size_t n) {
  if (target_ < 0 || offset + n > written_) return Status::kInvalid;
  return nv_.read(slotOffset(target_) + kHeaderBytes + offset, buf, n);
}

Status DualSlotStore::write(const uint8_t* buf, size_t n) {
  Status s = begin(n);
  if (s != Status::kOk) return s;
  s = append(buf, n);
  if (s != Status::kOk) return s;
  return commit(wire::crc32(buf, n));
}

}  // namespace apprentice::fw
