// Byte transports from the host to a firmware link or the sim endpoint: a TCP client and a
// serial line (any tty: a real /dev/ttyUSB0 or the simulator's /dev/pts/N), both on a
// non-blocking file descriptor with poll(), so reads take a timeout and can be interrupted.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "host/link/link_url.h"

namespace apprentice::link {

class Transport {
 public:
  virtual ~Transport();
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// Waits up to timeout_s (wall time) for bytes and returns how many were copied to buf;
  /// 0 on timeout or when interrupt() was called. Throws apprentice::Error naming the URL
  /// when the peer closed the link or it failed.
  size_t read(uint8_t* buf, size_t max, double timeout_s);
  /// Writes all n bytes, waiting up to timeout_s for room; throws apprentice::Error naming
  /// the URL on failure or timeout. Not thread-safe: callers serialize writes.
  void writeAll(const uint8_t* buf, size_t n, double timeout_s);
  /// Makes a read() blocked in another thread return 0 now (and the next one, once).
  void interrupt();
  /// The URL this transport was opened from, canonical form.
  const std::string& url() const { return url_; }

 protected:
  Transport(int fd, std::string url);

 private:
  int fd_ = -1;
  int wake_[2] = {-1, -1};
  std::string url_;
};

/// Connects to tcp://HOST:PORT within timeout_s; throws apprentice::Error naming the URL
/// (connection refused: is the firmware running?).
std::unique_ptr<Transport> openTcp(const LinkUrl& url, double timeout_s);
/// Opens a tty in raw mode (8N1, no flow control, no echo or translation) at url.baud and
/// discards whatever was waiting in it. Throws apprentice::Error naming the device when it
/// cannot be opened or is not a tty.
std::unique_ptr<Transport> openSerial(const LinkUrl& url);
/// openTcp or openSerial by the URL's kind.
std::unique_ptr<Transport> openTransport(const LinkUrl& url, double timeout_s);

}  // namespace apprentice::link
