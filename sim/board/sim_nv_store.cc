#include "sim/board/sim_nv_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/error.h"

namespace apprentice::sim {

SimNvStore::SimNvStore(const std::string& path, size_t size, size_t sector_size)
    : path_(path), sector_size_(sector_size) {
  if (size == 0 || sector_size == 0 || size % sector_size != 0)
    throw Error("nv store " + path + ": size " + std::to_string(size) +
                " must be a positive multiple of the sector size " + std::to_string(sector_size));
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("nv store " + path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    ::close(fd_);
    throw Error("nv store " + path + ": cannot stat: " + std::strerror(errno));
  }
  bytes_.assign(size, 0xFF);
  if (st.st_size == 0) {
    if (flush(0, size) != hal::Status::kOk) {
      ::close(fd_);
      throw Error("nv store " + path + ": cannot initialize: " + std::strerror(errno));
    }
  } else if (static_cast<size_t>(st.st_size) != size) {
    ::close(fd_);
    throw Error("nv store " + path + ": file has " + std::to_string(st.st_size) +
                " bytes, expected " + std::to_string(size));
  } else if (::pread(fd_, bytes_.data(), size, 0) != static_cast<ssize_t>(size)) {
    ::close(fd_);
    throw Error("nv store " + path + ": cannot read: " + std::strerror(errno));
  }
}

SimNvStore::~SimNvStore() {
  if (fd_ >= 0) ::close(fd_);
}

hal::Status SimNvStore::flush(size_t offset, size_t n) {
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::pwrite(fd_, bytes_.data() + offset + done, n - done,
                               static_cast<off_t>(offset + done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return hal::Status::kError;
    done += static_cast<size_t>(w);
  }
  return ::fdatasync(fd_) == 0 ? hal::Status::kOk : hal::Status::kError;
}

hal::Status SimNvStore::read(size_t offset, uint8_t* buf, size_t n) {
  if (offset > bytes_.size() || n > bytes_.size() - offset || (n > 0 && !buf))
    return hal::Status::kInvalid;
  std::copy(bytes_.begin() + offset, bytes_.begin() + offset + n, buf);
  return hal::Status::kOk;
}

hal::Status SimNvStore::eraseSector(size_t offset) {
  if (offset >= bytes_.size()) return hal::Status::kInvalid;
  const size_t start = offset / sector_size_ * sector_size_;
  std::fill(bytes_.begin() + start, bytes_.begin() + start + sector_size_, 0xFF);
  return flush(start, sector_size_);
}

hal::Status SimNvStore::write(size_t offset, const uint8_t* buf, size_t n) {
  if (offset > bytes_.size() || n > bytes_.size() - offset || (n > 0 && !buf))
    return hal::Status::kInvalid;
  size_t todo = n;
  const bool cut = cut_after_ >= 0;
  if (cut) {
    todo = std::min(n, static_cast<size_t>(cut_after_));
    cut_after_ = -1;
  }
  for (size_t i = 0; i < todo; ++i) bytes_[offset + i] &= buf[i];  // flash clears bits only
  const hal::Status st = flush(offset, todo);
  if (cut) return hal::Status::kError;
  return st;
}

}  // namespace apprentice::sim
