// The simulator's own endpoint for the host, separate from the firmware link: load a scene,
// read ground-truth object poses and simulated time. Same framing as the firmware link
// (COBS over message || CRC-32 LE, then 0x00), but the messages are libprotobuf
// apprentice.sim.SimRequest / SimResponse, so scenes are not bound by nanopb limits.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "proto/sim.pb.h"

namespace apprentice::sim {

/// Called from the sim loop thread for each request; its answer goes back to the requester
/// with the request's id. An exception it throws becomes {ok: false, error: what()}.
using SimRequestHandler = std::function<SimResponse(const SimRequest&)>;

class SimEndpointServer {
 public:
  /// What the server dropped, by reason.
  struct Counters {
    uint64_t requests = 0;      ///< requests handed to the handler
    uint64_t bad_frames = 0;    ///< bad COBS, bad CRC, truncated or oversize frames
    uint64_t bad_requests = 0;  ///< good frames that are not a SimRequest with a body
    uint64_t clients = 0;       ///< connections accepted so far
  };

  /// Listens on host:port (IPv4; port 0 picks a free port). Any number of hosts may be
  /// connected at once. Throws apprentice::Error naming host:port if it cannot listen.
  explicit SimEndpointServer(const std::string& host = "127.0.0.1", uint16_t port = 0);
  ~SimEndpointServer();
  SimEndpointServer(const SimEndpointServer&) = delete;
  SimEndpointServer& operator=(const SimEndpointServer&) = delete;

  /// Without blocking: accepts new hosts, reads what they sent, calls handler for every
  /// complete request and queues the answers. Returns the number of requests handled.
  int poll(const SimRequestHandler& handler);
  /// "tcp://HOST:PORT" with the real port.
  std::string url() const;
  uint16_t port() const { return port_; }
  const Counters& counters() const { return counters_; }
  /// Hosts connected now.
  size_t clientCount() const { return clients_.size(); }

 private:
  struct Client;
  void answer(Client& c, const SimResponse& resp);
  std::string host_;
  uint16_t port_ = 0;
  int listen_fd_ = -1;
  std::vector<std::unique_ptr<Client>> clients_;
  Counters counters_;
};

}  // namespace apprentice::sim
