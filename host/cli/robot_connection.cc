#include "host/cli/robot_connection.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "host/robot/camera_setup.h"
#include "host/robot/demo.h"

namespace apprentice::cli {

void Connection::addOptions(CLI::App* c, bool with_sim) {
  c->add_option("--link", link_url, "firmware link URL (tcp://HOST:PORT or serial:/dev/tty..?baud=N); "
                                    "without it a simulated robot is started");
  if (with_sim) c->add_option("--sim", sim_url, "sim-only endpoint URL of that firmware (ground truth, cameras)");
  c->add_option("--scene", scene_path, "scene file for the embedded simulator (JSON Scene)");
  c->add_option("--speedup", speedup, "embedded simulator: sim time per wall time (0 = unpaced)")
      ->capture_default_str();
  c->add_flag("--json", json, "print figures as JSON");
}

void Connection::startSimulatorIfNeeded() {
  if (!link_url.empty() || process) return;
  robot::SimProcessOptions o;
  o.scene_path = scene_path;
  o.speedup = speedup;
  if (no_ground_truth) o.extra_args.push_back("--no-ground-truth");
  process = std::make_unique<robot::SimProcess>(o);
  link_url = process->linkUrl();
  sim_url = process->simUrl();
}

link::LinkClient& Connection::open() {
  startSimulatorIfNeeded();
  client = std::make_unique<link::LinkClient>();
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
