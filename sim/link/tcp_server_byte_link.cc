#include "sim/link/tcp_server_byte_link.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "common/error.h"

namespace apprentice::sim {

TcpServerByteLink::TcpServerByteLink(const std::string& host, uint16_t port,
                                     size_t tx_buffer_bytes)
    : host_(host), tx_(tx_buffer_bytes) {
  const std::string where = "tcp://" + host + ":" + std::to_string(port);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1)
    throw Error("firmware link " + where + ": host '" + host +
                "' is not an IPv4 address such as 127.0.0.1");
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw Error("firmware link " + where + ": socket: " + strerror(errno));
  int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::listen(listen_fd_, 4) != 0) {
    const std::string why = strerror(errno);
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw Error("firmware link " + where + ": cannot listen: " + why);
  }
  socklen_t len = sizeof(addr);
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

TcpServerByteLink::~TcpServerByteLink() {
  dropPeer();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void TcpServerByteLink::dropPeer() {
  if (peer_fd_ >= 0) ::close(peer_fd_);
  peer_fd_ = -1;
  tx_.clear();
}

size_t TcpServerByteLink::read(uint8_t* buf, size_t max) {
  if (peer_fd_ < 0) {
    peer_fd_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (peer_fd_ < 0) return 0;
    int one = 1;
    ::setsockopt(peer_fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    tx_.clear();
  }
  if (!tx_.flush(peer_fd_, true)) {
    dropPeer();
    return 0;
  }
  if (max == 0) return 0;
  for (;;) {
    ssize_t r = ::recv(peer_fd_, buf, max, MSG_DONTWAIT);
    if (r > 0) return size_t(r);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return 0;
    dropPeer();  // orderly shutdown (0) or a reset
    return 0;
  }
}

size_t TcpServerByteLink::writable() const { return peer_fd_ < 0 ? 0 : tx_.free(); }

size_t TcpServerByteLink::write(const uint8_t* buf, size_t n) {
  if (peer_fd_ < 0) return 0;
  const size_t k = tx_.push(buf, n);
  if (!tx_.flush(peer_fd_, true)) dropPeer();
  return k;
}

std::string TcpServerByteLink::url() const {
  return "tcp://" + host_ + ":" + std::to_string(port_);
}

}  // namespace apprentice::sim
