// `apprentice teleop`: a person at the keyboard and mouse teleoperates the simulated arm
// through the glove (host/teleop), watching the scene camera's view with the tool and the
// path drawn on it; the run is recorded as a FixtureRun that `fixture train` learns from.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/cli/robot_connection.h"
#include "host/fixture/fixture_model.h"
#include "host/fixture/scenario.h"
#include "host/fixture_robot/run_figures.h"
#include "host/robot/camera_setup.h"
#include "host/teleop/path_camera.h"
#include "host/teleop/person_teleop.h"
#include "host/vision/camera_calibration.h"
#include "proto/teleop_report.pb.h"

namespace apprentice::cli {
namespace {

namespace fs = std::filesystem;

struct TeleopArgs {
  Connection con;
  std::string fixture, scenario, out, calibration;
  double frame_rate_hz = 10;
  double glove_noise_m = 0.001;
  double hand_speed_m_s = 0.15;
};

void checkOut(const std::string& out) {
  if (out.empty()) return;
  if (fs::path(out).extension() != ".pb")
    throw Error("--out " + out + ": give a .pb file (fixture train reads the *.pb files of a folder)");
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw Error("--out " + out + " is a directory; give a .pb file");
  const fs::path dir = fs::path(out).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) throw Error("--out " + out + ": no folder " + dir.string());
}

double pathLength(const fixture::FixtureRun& run) {
  double s = 0;
  for (int i = 1; i < run.samples_size(); ++i)
    s += (fixture_robot::toPoint(run.samples(i).tool_m()) - fixture_robot::toPoint(run.samples(i - 1).tool_m())).norm();
  return s;
}

void runTeleop(TeleopArgs& a) {
  // Everything that can be refused is refused before a simulator starts.
  teleop::requireDisplay("apprentice teleop");
  Connection& con = a.con;
  con.checkLinkAndSim("the live glove and the scene camera are on the sim endpoint");
  if (con.link_url.empty() && !(con.speedup > 0 && con.speedup <= 20))
    throw Error("--speedup must be in (0, 20]: a person teleoperates a paced simulator (1 is real time)");
  if (!con.link_url.empty() && !con.scene_path.empty())
    throw Error("--scene is for the simulator started here; the robot given by --link keeps its world");
  if (!con.link_url.empty() && a.calibration.empty())
    throw Error("give --calibration FILE (from apprentice camera calibrate) for a robot given by --link");
  if (!(a.frame_rate_hz > 0 && a.frame_rate_hz <= 60)) throw Error("--frame-rate must be in (0, 60] Hz");
  if (!(a.hand_speed_m_s > 0 && a.hand_speed_m_s <= 0.3))
    throw Error("--hand-speed must be in (0, 0.3] m/s (the firmware's teleoperation speed limit)");
  if (!(a.glove_noise_m >= 0 && a.glove_noise_m <= 0.05)) throw Error("--glove-noise-m must be in [0, 0.05] m");
  checkOut(a.out);
  std::optional<fixture::FixtureModel> model;
  if (!a.fixture.empty()) model = fixture::loadFixtureModel(a.fixture);
  std::optional<fixture::Scenario> scenario;
  if (!a.scenario.empty()) scenario = fixture::resolveScenario(a.scenario);
  std::optional<vision::CalibratedCamera> calibration;
  if (!a.calibration.empty()) {
    calibration = vision::loadCalibration(a.calibration);
    if (!calibration->base_from_camera)
      throw Error(a.calibration + ": the calibration has no camera pose in the base frame (calibrate the scene "
                                  "camera on the table: apprentice camera calibrate)");
  }
  // A scenario's path lies outside the default scene camera's view: the simulator started
  // here gets a camera over the path, calibrated there, unless the scene or --calibration
  // says which camera it is.
  sim::Scene scene;
  std::vector<Eigen::Vector3d> watched;
  if (con.link_url.empty()) {
    scene = con.scene();
    if (scenario && !calibration && scene.cameras_size() == 0) {
      watched = scenario->waypoints_m;
      watched.insert(watched.end(), scenario->detour_m.begin(), scenario->detour_m.end());
      scene = teleop::sceneForPath(scene, watched);
    }
  }

  const bool own = con.openWithSim("the live glove and the scene camera are on the sim endpoint");
  link::SimClient& sim = *con.sim_client;
  if (!calibration && !watched.empty()) {
    std::cerr << "calibrating the scene camera over the scenario's path first (no --calibration given)" << std::endl;
    calibration = robot::calibrateOnClearedTable(sim, scene, teleop::calibrationForPath(watched));
  }
  if (!calibration) calibration = con.calibration(sim, "", scene);
  if (own) sim.loadScene(scene);

  teleop::PersonTeleopOptions o;
  o.scenario = scenario;
  o.model = model ? &*model : nullptr;
  o.frame_rate_hz = a.frame_rate_hz;
  o.glove_noise_m = a.glove_noise_m;
  o.hand.hand_speed_m_s = a.hand_speed_m_s;
  o.speedup = own ? con.speedup : 0;
  o.progress = [](const std::string& s) { std::cerr << s << std::endl; };
  const teleop::PersonTeleopResult r = teleop::runPersonTeleop(*con.client, sim, *calibration, o);
  if (!a.out.empty()) fixture_robot::saveFixtureRun(a.out, r.run);

  teleop::TeleopReport rep;
  rep.set_out(a.out);
  rep.set_scenario(r.run.scenario());
  rep.set_fixture(r.run.fixture());
  rep.set_samples(static_cast<uint32_t>(r.run.samples_size()));
  rep.set_hand_samples(static_cast<uint32_t>(r.run.hand_size()));
  rep.set_duration_s(r.run.duration_s());
  *rep.mutable_tool_start_m() = r.run.samples(0).tool_m();
  *rep.mutable_tool_end_m() = r.run.samples(r.run.samples_size() - 1).tool_m();
  rep.set_path_length_m(pathLength(r.run));
  if (scenario) rep.set_rms_deviation_m(fixture_robot::computeRunFigures(r.run).rms_deviation_m);
  rep.set_hand_closures(static_cast<uint32_t>(r.hand_closures));
  rep.set_glove_poses(r.glove_poses);
  rep.set_stale_poses(r.stale_poses);
  rep.set_frames_shown(r.frames_shown);

  const auto& s = rep.tool_start_m();
  const auto& e = rep.tool_end_m();
  char line[400];
  std::snprintf(line, sizeof(line),
                "%u samples over %.1f s: the tool from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f) m, %.3f m of path; "
                "%u glove poses, the hand closed %u times",
                rep.samples(), rep.duration_s(), s.x_m(), s.y_m(), s.z_m(), e.x_m(), e.y_m(), e.z_m(),
                rep.path_length_m(), rep.glove_poses(), rep.hand_closures());
  std::ostringstream t;
  t << line;
  if (scenario) t << "\nrms deviation from the intended path of " << scenario->name << ": "
                  << std::round(rep.rms_deviation_m() * 10000) / 10 << " mm";
  t << (a.out.empty() ? "\nnot recorded (no --out)" : "\nrecorded to " + a.out);
  printReport(rep, con.json, t.str());
}

void addTeleop(CLI::App& root) {
  auto a = std::make_shared<TeleopArgs>();
  a->con.speedup = 1.0;
  CLI::App* c = root.add_subcommand(
      "teleop", "teleoperate the simulated arm from the keyboard and mouse through the glove, watching the scene "
                "camera; the run recorded as a fixture demonstration");
  a->con.addOptions(c);
  c->add_option("--fixture", a->fixture, "virtual-fixture model (.pb from fixture train): teleoperate with it");
  c->add_option("--scenario", a->scenario,
                "built-in (following, changed, obstacle) or a scenario JSON file: its path is drawn, the tool starts "
                "at its start");
  c->add_option("--out", a->out, "record the run (FixtureRun .pb, as fixture record writes)");
  c->add_option("--calibration", a->calibration,
                "the scene camera's calibration (camera calibrate); default: calibrate on the cleared table first");
  c->add_option("--glove-noise-m", a->glove_noise_m, "the simulated glove's white sensor noise per axis, m")
      ->capture_default_str();
  c->add_option("--hand-speed", a->hand_speed_m_s,
                "the hand's top speed towards where the mouse and keys put it, m/s (0, 0.3]")
      ->capture_default_str();
  c->add_option("--frame-rate", a->frame_rate_hz, "camera frames shown per second, (0, 60]")->capture_default_str();
  c->callback([a] { runTeleop(*a); });
}

CommandRegistrar reg(addTeleop);

}  // namespace
}  // namespace apprentice::cli
