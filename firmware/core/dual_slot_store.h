// A record kept in two slots of non-volatile memory, each with a header holding a generation
// counter, the length and a CRC-32 (DESIGN.md "Errors and bad input"). A write goes to the
// older slot and its header is programmed last, so a power cut at any byte leaves the newer
// complete copy readable.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "hal/nv_store.h"

namespace apprentice::fw {

class DualSlotStore {
 public:
  /// Two slots of slot_bytes each (multiples of the sector size) from region_offset.
  DualSlotStore(hal::NvStore& nv, size_t region_offset, size_t slot_bytes, uint32_t magic);

  /// Bytes of payload one slot can hold.
  size_t capacity() const { return slot_bytes_ - kHeaderBytes; }
  /// True when the region lies inside the store.
  bool usable() const;

  /// Finds the newest valid slot. Returns its payload length, or -1 when neither is valid.
  long find(uint32_t* generation = nullptr);
  /// Reads n bytes of the newest valid payload from offset.
  hal::Status read(size_t offset, uint8_t* buf, size_t n);

  /// Streaming write into the slot that is not the newest valid one.
  hal::Status begin(size_t total_len);
  hal::Status append(const uint8_t* buf, size_t n);
  /// Verifies the written payload against crc (CRC-32 of its bytes, read back from memory)
  /// and then programs the header. Returns kInvalid on a CRC or length mismatch.
  hal::Status commit(uint32_t crc);
  /// Reads back bytes of the write in progress (before commit), e.g. to check a model.
  hal::Status readPending(size_t offset, uint8_t* buf, size_t n);
  /// Abandons the write in progress; the newest valid copy stays as it was.
  void abort() { target_ = -1; }
  /// Whole-record write: begin + append + commit.
  hal::Status write(const uint8_t* buf, size_t n);

  uint32_t generation() const { return generation_; }

  static constexpr size_t kHeaderBytes = 16;

 private:
  struct Header {
    uint32_t magic, generation, length, crc;
  };
  bool readHeader(int slot, Header& h);
  bool slotValid(int slot, Header& h);
  size_t slotOffset(int slot) const { return region_ + slot * slot_bytes_; }

  hal::NvStore& nv_;
  size_t region_, slot_bytes_;
  uint32_t magic_;
  int newest_ = -1;
  uint32_t generation_ = 0;
  // Write in progress.
  int target_ = -1;
  size_t total_ = 0, written_ = 0, erased_until_ = 0;
};

}  // namespace apprentice::fw
