// The firmware link over a pseudo-terminal for the simulated firmware: the sim holds the
// master side; a host opens the slave (/dev/pts/N) as it would open a real /dev/ttyUSB0.
// read(), write() and writable() never block and never allocate.
#pragma once
#include <string>

#include "sim/link/sim_byte_link.h"
#include "sim/link/tx_queue.h"

namespace apprentice::sim {

class PtyByteLink final : public SimByteLink {
 public:
  /// Opens a new pty pair (posix_openpt, grantpt, unlockpt) in raw mode, non-blocking.
  /// Throws apprentice::Error when the system has no pty to give.
  explicit PtyByteLink(size_t tx_buffer_bytes = 64 * 1024);
  ~PtyByteLink() override;
  PtyByteLink(const PtyByteLink&) = delete;
  PtyByteLink& operator=(const PtyByteLink&) = delete;

  /// What the host wrote to the slave side. Returns 0 and marks the link disconnected once
  /// the host closes the slave (the master then reports a hang-up).
  size_t read(uint8_t* buf, size_t max) override;
  /// Free space in the transmit queue; 0 while disconnected.
  size_t writable() const override;
  size_t write(const uint8_t* buf, size_t n) override;
  /// False after the host closed the slave, until it is opened again. Like a UART, true
  /// before any host opened it (bytes written then wait in the pty for the first reader).
  bool connected() const override { return connected_; }
  /// "serial:/dev/pts/N?baud=115200" (a pty ignores the baud rate; the URL carries one so
  /// it has the same form as a real serial line's).
  std::string url() const override;
  /// The slave's path, e.g. "/dev/pts/7".
  const std::string& slavePath() const { return slave_path_; }

 private:
  void updateConnected();
  int master_fd_ = -1;
  std::string slave_path_;
  bool connected_ = true;
  TxQueue tx_;
};

}  // namespace apprentice::sim
