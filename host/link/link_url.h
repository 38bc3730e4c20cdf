// Link URLs, the one way a host names a firmware link (or the sim endpoint):
//   tcp://HOST:PORT                  e.g. tcp://127.0.0.1:5555
//   serial:/dev/PATH[?baud=N]        e.g. serial:/dev/pts/7?baud=115200, serial:/dev/ttyUSB0
#pragma once
#include <cstdint>
#include <string>

namespace apprentice::link {

/// Baud rate used when a serial URL has no ?baud=.
constexpr uint32_t kDefaultBaud = 115200;

struct LinkUrl {
  enum class Kind { kTcp, kSerial };
  Kind kind = Kind::kTcp;
  std::string host;        ///< kTcp: host name or IPv4 address
  uint16_t port = 0;       ///< kTcp: 1..65535
  std::string device;      ///< kSerial: absolute path of the tty, e.g. "/dev/ttyUSB0"
  uint32_t baud = kDefaultBaud;  ///< kSerial: one of the termios standard rates
  /// The URL in canonical form (serial always with ?baud=).
  std::string str() const;
};

/// Parses a link URL. Throws apprentice::Error naming the URL and what is wrong with it
/// (unknown scheme, missing or out-of-range port, relative device path, unknown query key,
/// unsupported baud rate).
LinkUrl parseLinkUrl(const std::string& url);

/// True if termios has a speed constant for baud (1200 ... 4000000).
bool isSupportedBaud(uint32_t baud);

}  // namespace apprentice::link
