#include "sim/link/tx_queue.h"

#include <errno.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>

#include "common/error.h"

namespace apprentice::sim {

TxQueue::TxQueue(size_t capacity_bytes) {
  if (capacity_bytes == 0) throw Error("TxQueue: capacity_bytes must be > 0");
  buf_.resize(capacity_bytes);
}

size_t TxQueue::push(const uint8_t* p, size_t n) {
  const size_t k = std::min(n, free());
  for (size_t i = 0; i < k; ++i) buf_[(head_ + size_ + i) % buf_.size()] = p[i];
  size_ += k;
  return k;
}

bool TxQueue::flush(int fd, bool is_socket) {
  while (size_ > 0) {
    const size_t chunk = std::min(size_, buf_.size() - head_);
    ssize_t r = is_socket ? ::send(fd, buf_.data() + head_, chunk, MSG_DONTWAIT | MSG_NOSIGNAL)
                          : ::write(fd, buf_.data() + head_, chunk);
    if (r < 0) {
      if (errno == EINTR) continue;
      return errno == EAGAIN || errno == EWOULDBLOCK;
    }
    if (r == 0) return true;
    head_ = (head_ + size_t(r)) % buf_.size();
    size_ -= size_t(r);
    if (size_ == 0) head_ = 0;
  }
  return true;
}

}  // namespace apprentice::sim
