// Fuzz target: the simulator's scene file (`apprentice-firmware --scene`, `apprentice sim
// --scene`): protobuf JSON, then the world's checks (sim/robot/sim_world.h validateScene) and the
// cameras' (sim/board/sim_cameras.h SimCameras::loadScene), as the board takes a scene.
#include "common/files.h"
#include "sim/board/sim_cameras.h"
#include "sim/robot/sim_world.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) {
  apprentice::sim::Scene scene;
  apprentice::readJsonFile(path, scene);
  const apprentice::sim::Scene valid = apprentice::sim::validateScene(scene);
  apprentice::sim::SimCameras cameras;
  cameras.loadScene(valid);
}
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
