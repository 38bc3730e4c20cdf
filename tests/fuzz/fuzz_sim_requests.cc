// Fuzz target: the sim endpoint's requests (proto/sim.proto SimRequest) as the simulated board
// serves them (sim/board/simulated_board.h SimulatedBoard::handle), between control ticks. The
// input is a series of requests, each a 2-byte length and its bytes; the board starts from the
// default scene each time, its cameras an eighth of their size (rendering under the sanitizers
// is slow). What must hold: every answer carries its request's id; a refused
// request changes no object's pose; the world stays finite.
#include <cmath>
#include <string>

#include "hal/fake/fake_hal.h"
#include "sim/board/sim_cameras.h"
#include "sim/board/simulated_board.h"
#include "sim/robot/sim_world.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using apprentice::sim::SimRequest;
using apprentice::sim::SimResponse;

struct Bench {
  apprentice::hal::fake::FakeByteLink link;
  apprentice::sim::SimulatedBoard board{link, options()};
  static apprentice::sim::BoardOptions options() {
    apprentice::sim::BoardOptions o;
    o.speedup = 0;
    return o;
  }
};

/// The default scene with the default cameras at an eighth of their size.
apprentice::sim::Scene smallCameraScene() {
  apprentice::sim::Scene scene = apprentice::sim::defaultScene();
  for (apprentice::sim::CameraSpec c : apprentice::sim::defaultCameras()) {
    c.set_width(c.width() / 8);
    c.set_height(c.height() / 8);
    c.set_fx(c.fx() / 8);
    c.set_fy(c.fy() / 8);
    c.set_cx(c.cx() / 8);
    c.set_cy(c.cy() / 8);
    *scene.add_cameras() = c;
  }
  return scene;
}

SimResponse poses(apprentice::sim::SimulatedBoard& board) {
  SimRequest r;
  r.set_id(1);
  r.set_get_poses(true);
  return board.handle(r);
}

bool samePoses(const SimResponse& a, const SimResponse& b) {
  if (a.poses_size() != b.poses_size()) return false;
  for (int i = 0; i < a.poses_size(); ++i)
    if (a.poses(i).SerializeAsString() != b.poses(i).SerializeAsString()) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Bench* bench = new Bench;  // Simbody's world and the firmware: built once
  apprentice::sim::SimulatedBoard& board = bench->board;
  static const apprentice::sim::Scene start = smallCameraScene();
  board.loadScene(start);
  SimRequest reveal;
  reveal.set_reveal_ground_truth(true);
  board.handle(reveal);
  size_t at = 0;
  for (int n = 0; at + 2 <= size && n < 16; ++n) {
    const size_t len = data[at] | size_t(data[at + 1]) << 8;
    at += 2;
    if (len > size - at) break;
    SimRequest req;
    const bool parsed = req.ParseFromArray(data + at, int(len));
    at += len;
    if (!parsed) continue;
    const SimResponse before = poses(board);
    const SimResponse r = board.handle(req);
    FUZZ_CHECK(r.id() == req.id());
    if (!r.ok()) {
      FUZZ_CHECK(!r.error().empty());
      FUZZ_CHECK(samePoses(before, poses(board)));
    }
    for (int t = 0; t < 5; ++t) board.tick();
    const SimResponse after = poses(board);
    for (const auto& p : after.poses()) {
      const auto& q = p.pose();
      FUZZ_CHECK(std::isfinite(q.position_m().x()) && std::isfinite(q.position_m().y()) &&
                 std::isfinite(q.position_m().z()) && std::isfinite(q.qw()));
    }
  }
  return 0;
}
