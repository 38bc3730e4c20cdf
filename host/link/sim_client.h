// The host's client of the simulator's sim-only endpoint (SimEndpointServer): load a scene,
// read ground-truth object poses and the simulated time. Synchronous request/answer.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/link/transport.h"
#include "proto/sim.pb.h"

namespace apprentice::link {

class SimClient {
 public:
  /// Connects to the sim endpoint at url (tcp://HOST:PORT). Throws apprentice::Error for a
  /// bad URL or when it cannot connect within timeout_s.
  explicit SimClient(const std::string& url, double timeout_s = 5.0);
  ~SimClient();

  /// Sends req with a fresh id and waits up to timeout_s for the SimResponse with that id.
  /// Throws apprentice::Error on timeout, on a closed link, or when the simulator answers
  /// ok = false (with its error text).
  sim::SimResponse request(sim::SimRequest req, double timeout_s = 10.0);
  /// Replaces the world with scene (and resets the robot to its home posture).
  void loadScene(const sim::Scene& scene, double timeout_s = 30.0);
  /// Ground-truth poses of every object in the scene.
  std::vector<sim::ObjectPose> getPoses(double timeout_s = 10.0);
  /// Ground-truth pose of the named object; throws apprentice::Error naming it if absent.
  sim::Pose3 getPose(const std::string& name, double timeout_s = 10.0);
  /// Simulated time now, microseconds.
  uint64_t getTime_us(double timeout_s = 10.0);
  const std::string& url() const { return transport_->url(); }

 private:
  struct Decoder;
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<Decoder> decoder_;
  uint32_t next_id_ = 1;
};

}  // namespace apprentice::link
