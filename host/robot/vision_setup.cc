#include "host/robot/vision_setup.h"

#include "common/error.h"
#include "host/robot/camera_setup.h"
#include "host/robot/object_teaching.h"

namespace apprentice::robot {

const char* perceptionName(Perception p) { return p == Perception::kVision ? "vision" : "ground-truth"; }

Perception parsePerception(const std::string& text) {
  if (text == "vision") return Perception::kVision;
  if (text == "ground-truth") return Perception::kGroundTruth;
  throw Error("--perception: '" + text + "' is neither vision nor ground-truth");
}

namespace {
vision::CalibratedCamera loadCalibrationOption(const std::string& path) {
  try {
    return vision::loadCalibration(path);
  } catch (const Error& e) {
    throw Error(std::string("--calibration: ") + e.what());
  }
}
std::vector<vision::TableObject> loadModelsOption(const std::string& dir) {
  try {
    return vision::loadTableObjects(dir);
  } catch (const Error& e) {
    throw Error(std::string("--models: ") + e.what());
  }
}
}  // namespace

void checkVisionSetupSources(const VisionSetupSources& s) {
  if (!s.calibration_path.empty()) {
    const vision::CalibratedCamera c = loadCalibrationOption(s.calibration_path);
    if (!c.base_from_camera)
      throw Error("--calibration: " + s.calibration_path +
                  " has no camera pose on the table (calibrate the scene camera, not the wrist camera)");
  }
  if (!s.models_dir.empty()) loadModelsOption(s.models_dir);
}

void requireModels(const VisionSetup& setup, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    bool found = false;
    for (const auto& m : setup.models) found = found || m.name == name;
    if (found) continue;
    for (const auto& [object, why] : setup.not_learned)
      if (object == name) throw Error("the scene camera could not learn object '" + name + "': " + why);
    throw Error("no learned model of object '" + name + "'");
  }
}

VisionSetup setUpVision(link::SimClient& sim, const sim::Scene& scene, const VisionSetupSources& sources) {
  checkVisionSetupSources(sources);
  VisionSetup v;
  v.calibration = sources.calibration_path.empty() ? calibrateOnClearedTable(sim, scene)
                                                   : loadCalibrationOption(sources.calibration_path);
  if (sources.models_dir.empty()) {
    TaughtObjects taught = teachSceneObjects(sim, withArmOutOfView(scene), v.calibration);
    v.models = std::move(taught.learned);
    v.not_learned = std::move(taught.not_learned);
  } else {
    v.models = loadModelsOption(sources.models_dir);
    for (const sim::SceneObject& o : scene.objects()) {
      bool found = false;
      for (const auto& m : v.models) found = found || m.name == o.name();
      if (!found) v.not_learned.emplace_back(o.name(), "no model of it in " + sources.models_dir);
    }
  }
  // Calibrating and teaching changed the world: put the scene back as it was asked for.
  if (sources.calibration_path.empty() || sources.models_dir.empty()) sim.loadScene(scene);
  return v;
}

namespace {
vision::CalibratedCamera loadWristCalibration(const std::string& path) {
  vision::CalibratedCamera c;
  try {
    c = vision::loadCalibration(path);
  } catch (const Error& e) {
    throw Error(std::string("--wrist-calibration: ") + e.what());
  }
  if (!c.flange_from_camera)
    throw Error("--wrist-calibration: " + path +
                " has no camera pose on the flange (calibrate it with camera calibrate --camera wrist)");
  return c;
}
}  // namespace

void checkWristCalibrationFile(const std::string& path) {
  if (!path.empty()) loadWristCalibration(path);
}

vision::CalibratedCamera setUpWristCamera(link::LinkClient& link, link::SimClient& sim, const sim::Scene& scene,
                                          const std::string& path) {
  if (!path.empty()) return loadWristCalibration(path);
  sim.loadScene(withoutObjects(withArmOutOfView(scene)));
  vision::CalibratedCamera c = calibrateWristCamera(link, sim).camera;
  sim.loadScene(scene);
  return c;
}

void revealGroundTruth(link::SimClient& sim) {
  sim::SimRequest reveal;
  reveal.set_reveal_ground_truth(true);
  sim.request(reveal);
}

}  // namespace apprentice::robot
