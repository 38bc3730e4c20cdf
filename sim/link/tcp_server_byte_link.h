// The firmware link over TCP for the simulated firmware: a non-blocking listening socket that
// serves one host at a time. read(), write() and writable() never block and never allocate.
#pragma once
#include <cstdint>
#include <string>

#include "sim/link/sim_byte_link.h"
#include "sim/link/tx_queue.h"

namespace apprentice::sim {

class TcpServerByteLink final : public SimByteLink {
 public:
  /// Listens on host:port (IPv4 dotted address; "127.0.0.1" keeps it on loopback). Port 0
  /// picks a free port; url() tells which. tx_buffer_bytes is the queue between write() and
  /// the socket. Throws apprentice::Error naming host:port if it cannot listen.
  explicit TcpServerByteLink(const std::string& host = "127.0.0.1", uint16_t port = 0,
                             size_t tx_buffer_bytes = 256 * 1024);
  ~TcpServerByteLink() override;
  TcpServerByteLink(const TcpServerByteLink&) = delete;
  TcpServerByteLink& operator=(const TcpServerByteLink&) = delete;

  /// Accepts a waiting host when none is attached, then returns what that host sent. When
  /// the host disconnects the call that notices returns 0 and a later call accepts the next
  /// host (one peer at a time; others wait in the listen backlog).
  size_t read(uint8_t* buf, size_t max) override;
  /// Free space in the transmit queue; 0 while no host is attached.
  size_t writable() const override;
  /// Queues up to n bytes and sends what the socket takes now.
  size_t write(const uint8_t* buf, size_t n) override;
  /// True while a host is attached.
  bool connected() const override { return peer_fd_ >= 0; }
  /// "tcp://HOST:PORT" with the real port.
  std::string url() const override;
  /// The port listened on (the real one when 0 was asked for).
  uint16_t port() const { return port_; }

 private:
  void dropPeer();
  std::string host_;
  uint16_t port_ = 0;
  int listen_fd_ = -1;
  int peer_fd_ = -1;
  TxQueue tx_;
};

}  // namespace apprentice::sim
