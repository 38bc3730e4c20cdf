// A hal::ByteLink the simulated firmware serves its host on, with the URL a host connects to.
#pragma once
#include <string>

#include "hal/byte_link.h"

namespace apprentice::sim {

class SimByteLink : public hal::ByteLink {
 public:
  /// The link URL for the host, e.g. "tcp://127.0.0.1:40123" or
  /// "serial:/dev/pts/7?baud=115200" (the form host/link's parseLinkUrl reads).
  virtual std::string url() const = 0;
};

}  // namespace apprentice::sim
