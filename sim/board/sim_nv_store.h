// The simulated board's non-volatile memory: flash in a file.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/nv_store.h"

namespace apprentice::sim {

/// NOR-flash-like store in a file: erase sets a sector to 0xFF, programming can only clear
/// bits (1 -> 0), every operation is written through to the file (pwrite + fdatasync).
class SimNvStore final : public hal::NvStore {
 public:
  /// Opens or creates `path` (a new file is fully erased). Throws apprentice::Error if the
  /// file cannot be opened or has another size, or size is not a multiple of sector_size.
  SimNvStore(const std::string& path, size_t size = 64 * 1024, size_t sector_size = 4096);
  ~SimNvStore() override;
  SimNvStore(const SimNvStore&) = delete;
  SimNvStore& operator=(const SimNvStore&) = delete;

  size_t size() const override { return bytes_.size(); }
  size_t sectorSize() const override { return sector_size_; }
  hal::Status read(size_t offset, uint8_t* buf, size_t n) override;
  hal::Status eraseSector(size_t offset) override;
  /// Programs bytes (stored = old AND new, as flash does). kInvalid out of range.
  hal::Status write(size_t offset, const uint8_t* buf, size_t n) override;

  /// Fault injection: the next write stores only its first `bytes` bytes and returns kError,
  /// as a power cut would leave it. Erases are not affected.
  void cutPowerAfter(size_t bytes) { cut_after_ = static_cast<long long>(bytes); }

 private:
  hal::Status flush(size_t offset, size_t n);
  std::string path_;
  size_t sector_size_;
  std::vector<uint8_t> bytes_;
  int fd_ = -1;
  long long cut_after_ = -1;
};

}  // namespace apprentice::sim
