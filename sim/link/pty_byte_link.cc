#include "sim/link/pty_byte_link.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include "common/error.h"

namespace apprentice::sim {

PtyByteLink::PtyByteLink(size_t tx_buffer_bytes) : tx_(tx_buffer_bytes) {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_fd_ < 0) throw Error(std::string("serial:pty: posix_openpt: ") + strerror(errno));
  char name[128];
  if (::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0 ||
      ::ptsname_r(master_fd_, name, sizeof(name)) != 0) {
    const std::string why = strerror(errno);
    ::close(master_fd_);
    throw Error("serial:pty: cannot prepare the pseudo-terminal: " + why);
  }
  slave_path_ = name;
  // Raw mode on the pair (the line discipline lives on the slave side; the master's termios
  // is the slave's): no echo, no line editing, no CR/LF translation, 8-bit clean.
  termios t{};
  if (::tcgetattr(master_fd_, &t) == 0) {
    ::cfmakeraw(&t);
    ::cfsetispeed(&t, B115200);
    ::cfsetospeed(&t, B115200);
    ::tcsetattr(master_fd_, TCSANOW, &t);
  }
}

PtyByteLink::~PtyByteLink() {
  if (master_fd_ >= 0) ::close(master_fd_);
}

void PtyByteLink::updateConnected() {
  pollfd p{master_fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return;
  const bool now = (p.revents & POLLHUP) == 0;
  if (now != connected_) tx_.clear();  // nothing queued for one host goes to the next
  connected_ = now;
}

size_t PtyByteLink::read(uint8_t* buf, size_t max) {
  updateConnected();
  if (!connected_) return 0;
  tx_.flush(master_fd_, false);
  if (max == 0) return 0;
  for (;;) {
    ssize_t r = ::read(master_fd_, buf, max);
    if (r > 0) return size_t(r);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno == EIO) {  // the slave was closed between poll and read
      connected_ = false;
      tx_.clear();
    }
    return 0;
  }
}

size_t PtyByteLink::writable() const { return connected_ ? tx_.free() : 0; }

size_t PtyByteLink::write(const uint8_t* buf, size_t n) {
  if (!connected_) return 0;
  const size_t k = tx_.push(buf, n);
  tx_.flush(master_fd_, false);
  return k;
}

std::string PtyByteLink::url() const { return "serial:" + slave_path_ + "?baud=115200"; }

}  // namespace apprentice::sim
