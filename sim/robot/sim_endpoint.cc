#include "sim/robot/sim_endpoint.h"

#include "common/error.h"

namespace apprentice::sim {

SimResponse serveSimRequest(SimWorld& world, const SimRequest& request) {
  SimResponse r;
  r.set_id(request.id());
  try {
    switch (request.body_case()) {
      case SimRequest::kLoadScene:
        world.loadScene(request.load_scene());
        break;
      case SimRequest::kGetPoses:
      case SimRequest::kGetTime:
        break;
      case SimRequest::BODY_NOT_SET:
        throw Error("sim request " + std::to_string(request.id()) + ": no body");
      default:  // the operator and the glove need a board: apprentice-firmware serves them
        throw Error("sim request " + std::to_string(request.id()) + ": not served without a board");
    }
    r.set_ok(true);
    if (request.body_case() != SimRequest::kGetTime)
      for (const ObjectPose& p : world.objectPoses()) *r.add_poses() = p;
  } catch (const Error& e) {
    r.set_ok(false);
    r.set_error(e.what());
    r.clear_poses();
  }
  r.set_time_us(world.time_us());
  return r;
}

}  // namespace apprentice::sim
