#include "sim/link/open_firmware_link.h"

#include <cctype>

#include "common/error.h"
#include "sim/link/pty_byte_link.h"
#include "sim/link/tcp_server_byte_link.h"

namespace apprentice::sim {

std::unique_ptr<SimByteLink> openFirmwareLink(const std::string& spec) {
  const std::string usage =
      "expected tcp://HOST:PORT (e.g. tcp://127.0.0.1:0 for any free port) or serial:pty";
  if (spec == "serial:pty") return std::make_unique<PtyByteLink>();
  const std::string tcp = "tcp://";
  if (spec.compare(0, tcp.size(), tcp) == 0) {
    const std::string rest = spec.substr(tcp.size());
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size())
      throw Error("firmware link '" + spec + "': missing host or port; " + usage);
    const std::string host = rest.substr(0, colon), port_text = rest.substr(colon + 1);
    if (port_text.size() > 5)
      throw Error("firmware link '" + spec + "': port '" + port_text + "' is not 0..65535");
    for (char c : port_text)
      if (!std::isdigit(static_cast<unsigned char>(c)))
        throw Error("firmware link '" + spec + "': port '" + port_text + "' is not a number");
    const long port = std::stol(port_text);
    if (port > 65535)
      throw Error("firmware link '" + spec + "': port " + port_text + " is not 0..65535");
    return std::make_unique<TcpServerByteLink>(host, static_cast<uint16_t>(port));
  }
  if (spec.compare(0, 7, "serial:") == 0)
    throw Error("firmware link '" + spec +
                "': the simulated firmware can only serve a new pseudo-terminal, serial:pty");
  throw Error("firmware link '" + spec + "': " + usage);
}

}  // namespace apprentice::sim
