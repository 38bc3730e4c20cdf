// Opens the link the simulated firmware serves, from the spec given to
// `apprentice-firmware --link SPEC`.
#pragma once
#include <memory>
#include <string>

#include "sim/link/sim_byte_link.h"

namespace apprentice::sim {

/// "tcp://127.0.0.1:0" (any free port), "tcp://HOST:PORT" (HOST an IPv4 address, PORT
/// 0..65535) or "serial:pty" (a new pseudo-terminal). Throws apprentice::Error naming the
/// spec for anything else or when it cannot be opened. The returned link's url() is what
/// the host connects to.
std::unique_ptr<SimByteLink> openFirmwareLink(const std::string& spec);

}  // namespace apprentice::sim
