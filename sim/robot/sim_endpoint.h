// The sim-only host endpoint's semantics (proto/sim.proto SimRequest -> SimResponse), apart
// from its transport: load or reset a scene, read ground-truth object poses and sim time.
#pragma once
#include "proto/sim.pb.h"
#include "sim/robot/sim_world.h"

namespace apprentice::sim {

/// Serves one request on `world`. Never throws for bad input: a scene that fails validation
/// (or a request with no body) gives ok = false and the reason in `error`, and the world is
/// left as it was. Every response carries the request id, the sim time and, when ok, the
/// object poses (for load_scene: the poses right after loading).
SimResponse serveSimRequest(SimWorld& world, const SimRequest& request);

}  // namespace apprentice::sim
