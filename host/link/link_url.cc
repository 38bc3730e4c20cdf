#include "host/link/link_url.h"

#include <cctype>

#include "common/error.h"

namespace apprentice::link {
namespace {

const uint32_t kBauds[] = {1200,    2400,    4800,    9600,    19200,   38400,   57600,
                           115200,  230400,  460800,  500000,  576000,  921600,  1000000,
                           1152000, 1500000, 2000000, 2500000, 3000000, 3500000, 4000000};

bool allDigits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

bool isSupportedBaud(uint32_t baud) {
  for (uint32_t b : kBauds)
    if (b == baud) return true;
  return false;
}

std::string LinkUrl::str() const {
  if (kind == Kind::kTcp) return "tcp://" + host + ":" + std::to_string(port);
  return "serial:" + device + "?baud=" + std::to_string(baud);
}

LinkUrl parseLinkUrl(const std::string& url) {
  const std::string where = "link URL '" + url + "': ";
  const std::string forms = "expected tcp://HOST:PORT or serial:/dev/DEVICE?baud=N";
  LinkUrl out;
  if (url.rfind("tcp://", 0) == 0) {
    out.kind = LinkUrl::Kind::kTcp;
    const std::string rest = url.substr(6);
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos) throw Error(where + "missing :PORT; " + forms);
    out.host = rest.substr(0, colon);
    const std::string port = rest.substr(colon + 1);
    if (out.host.empty()) throw Error(where + "missing HOST; " + forms);
    for (char c : out.host)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_'))
        throw Error(where + "host '" + out.host + "' is not a host name or IPv4 address");
    if (!allDigits(port) || port.size() > 5 || std::stol(port) < 1 || std::stol(port) > 65535)
      throw Error(where + "port '" + port + "' is not a number in 1..65535");
    out.port = static_cast<uint16_t>(std::stol(port));
    return out;
  }
  if (url.rfind("serial:", 0) == 0) {
    out.kind = LinkUrl::Kind::kSerial;
    std::string rest = url.substr(7);
    const size_t q = rest.find('?');
    out.device = rest.substr(0, q);
    if (out.device.empty() || out.device[0] != '/')
      throw Error(where + "device '" + out.device + "' must be an absolute path such as " +
                  "/dev/ttyUSB0");
    if (q != std::string::npos) {
      std::string query = rest.substr(q + 1);
      size_t start = 0;
      while (start <= query.size()) {
        size_t amp = query.find('&', start);
        std::string kv = query.substr(start, amp == std::string::npos ? amp : amp - start);
        const size_t eq = kv.find('=');
        const std::string key = kv.substr(0, eq);
        const std::string value = eq == std::string::npos ? "" : kv.substr(eq + 1);
        if (key != "baud") throw Error(where + "unknown option '" + key + "' (only baud=N)");
        if (!allDigits(value) || value.size() > 7 ||
            !isSupportedBaud(static_cast<uint32_t>(std::stoul(value))))
          throw Error(where + "baud '" + value +
                      "' is not a supported rate (1200 ... 115200 ... 4000000)");
        out.baud = static_cast<uint32_t>(std::stoul(value));
        if (amp == std::string::npos) break;
        start = amp + 1;
      }
    }
    return out;
  }
  throw Error(where + forms);
}

}  // namespace apprentice::link
