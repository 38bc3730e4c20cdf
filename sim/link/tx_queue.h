// A fixed-capacity byte queue between ByteLink::write() and a non-blocking file descriptor,
// so writable() can promise exactly how many bytes will be taken without loss. The storage is
// allocated once at construction; push, flush and clear never allocate.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace apprentice::sim {

class TxQueue {
 public:
  /// capacity_bytes: how much may wait for the file descriptor (> 0).
  explicit TxQueue(size_t capacity_bytes);
  /// Free space in bytes.
  size_t free() const { return buf_.size() - size_; }
  /// Bytes waiting.
  size_t size() const { return size_; }
  /// Appends up to n bytes; returns how many were taken (min(n, free())).
  size_t push(const uint8_t* p, size_t n);
  /// Writes what fd takes now without blocking (send with MSG_NOSIGNAL when is_socket).
  /// Returns false when fd failed for a reason other than "would block" (peer gone).
  bool flush(int fd, bool is_socket);
  /// Drops everything waiting (the peer changed).
  void clear() { head_ = size_ = 0; }

 private:
  std::vector<uint8_t> buf_;
  size_t head_ = 0, size_ = 0;
};

}  // namespace apprentice::sim
