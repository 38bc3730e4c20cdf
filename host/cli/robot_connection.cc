#include "host/cli/robot_connection.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "host/robot/camera_setup.h"
#include "host/robot/demo.h"
#include "host/robot/vision_setup.h"

namespace apprentice::cli {

void Connection::addOptions(CLI::App* c, bool with_sim, bool with_scene_and_json) {
  c->add_option("--link", link_url, "firmware link URL (tcp://HOST:PORT or serial:/dev/tty..?baud=N); "
                                    "without it a simulated robot is started");
  c->add_option("--key", key_path, "pre-shared link key file (hex, mode 0600): authenticate the link "
                                   "(docs/link.md); the simulated robot started here gets it too");
  if (with_sim)
    c->add_option("--sim", sim_url, "sim-only endpoint URL of that firmware (scenes, cameras, ground truth)");
  if (with_scene_and_json) c->add_option("--scene", scene_path, "scene file for the embedded simulator (JSON Scene)");
  c->add_option("--speedup", speedup, "embedded simulator: sim time per wall time (0 = unpaced)")
      ->capture_default_str();
  if (with_scene_and_json) c->add_flag("--json", json, "print figures as JSON");
}

void Connection::checkLinkAndSim(const std::string& why) const {
  if (!std::isfinite(speedup) || speedup < 0) throw Error("--speedup must be >= 0");
  if (!link_url.empty() && sim_url.empty()) throw Error("--link needs --sim URL too: " + why);
  if (link_url.empty() && !sim_url.empty()) throw Error("--sim needs --link URL of the same firmware");
}

bool Connection::openWithSim(const std::string& why) {
  checkLinkAndSim(why);
  const bool own = link_url.empty();
  open();
  sim_client = std::make_unique<link::SimClient>(sim_url);
  return own;
}

void PerceptionOptions::addOptions(CLI::App* c) {
  c->add_option("--perception", perception,
                "vision: the scene camera finds the objects (the simulator started here refuses ground truth until "
                "the run is over, then it scores the run); ground-truth: the simulator's object poses")
      ->capture_default_str();
  c->add_option("--calibration", sources.calibration_path,
                "vision: the scene camera's calibration (camera calibrate); default: calibrate on the cleared table");
  c->add_option("--models", sources.models_dir,
                "vision: folder of object models (teach objects); default: teach the scene's objects first");
}

robot::Perception PerceptionOptions::check(const std::string& link_url) const {
  const robot::Perception p = robot::parsePerception(perception);
  const bool vision = p == robot::Perception::kVision;
  if (!vision && (!sources.calibration_path.empty() || !sources.models_dir.empty()))
    throw Error("--calibration and --models are for --perception vision");
  robot::checkVisionSetupSources(sources);
  if (vision && !link_url.empty() && (sources.calibration_path.empty() || sources.models_dir.empty()))
    throw Error("--perception vision with --link needs --calibration and --models: teaching here would "
                "replace the world of that simulator");
  return p;
}

void Connection::startSimulatorIfNeeded() {
  if (!link_url.empty() || process) return;
  robot::SimProcessOptions o;
  o.scene_path = scene_path;
  o.speedup = speedup;
  if (no_ground_truth) o.extra_args.push_back("--no-ground-truth");
  if (!key_path.empty()) o.extra_args.insert(o.extra_args.end(), {"--key", key_path});
  process = std::make_unique<robot::SimProcess>(o);
  link_url = process->linkUrl();
  sim_url = process->simUrl();
}

link::LinkClient& Connection::open() {
  startSimulatorIfNeeded();
  client = std::make_unique<link::LinkClient>(link::linkOptionsWithKey(key_path));
  client->open(link_url);
  return *client;
}

sim::Scene Connection::scene() const {
  if (scene_path.empty()) return robot::demoScene();
  sim::Scene s;
  readJsonFile(scene_path, s);
  return s;
}

vision::CalibratedCamera Connection::calibration(link::SimClient& sim, const std::string& path,
                                                 const sim::Scene& scene) {
  if (!path.empty()) return vision::loadCalibration(path);
  if (!process)
    throw Error("give --calibration FILE (from apprentice camera calibrate) for a robot given by --link");
  std::fprintf(stderr, "calibrating the scene camera first (no --calibration given)\n");
  return robot::calibrateOnClearedTable(sim, scene);
}

link::SimClient Connection::sim(const std::string& what) {
  if (sim_url.empty())
    throw Error("this needs " + what + ": give --sim URL of the simulator (printed by apprentice sim) "
                "or leave out --link");
  return link::SimClient(sim_url);
}

void WristRefineOptions::addOptions(CLI::App* c) {
  c->add_flag("--wrist-refine", refine,
              "vision: before each pick, look again with the wrist camera from above the object and grasp where "
              "it sees it");
  c->add_option("--wrist-calibration", calibration_path,
                "vision, --wrist-refine: the wrist camera's calibration (camera calibrate --camera wrist); default: "
                "calibrate it on the cleared table");
}

void WristRefineOptions::check(bool vision) const {
  if (!vision && refine) throw Error("--wrist-refine is for --perception vision");
  if (!refine && !calibration_path.empty()) throw Error("--wrist-calibration goes with --wrist-refine");
  robot::checkWristCalibrationFile(calibration_path);
}

std::vector<double> parseList(const std::string& text, const std::string& what, size_t n_min,
                              size_t n_max) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw Error(what + ": '" + item + "' is not a number");
    v.push_back(x);
  }
  if (v.size() < n_min || v.size() > n_max)
    throw Error(what + ": expected " + std::to_string(n_min) +
                (n_min == n_max ? "" : " to " + std::to_string(n_max)) + " comma-separated numbers, got " +
                std::to_string(v.size()));
  return v;
}

}  // namespace apprentice::cli
