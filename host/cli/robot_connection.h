// Where a robot command's robot is: a simulated robot (apprentice-firmware) that the command
// starts and stops, or a firmware given by --link, with its simulator's sim endpoint by --sim.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"
#include "host/robot/vision_setup.h"
#include "host/vision/camera_calibration.h"

namespace apprentice::cli {

struct Connection {
  std::string link_url, sim_url, scene_path;
  std::string key_path;  ///< --key: the link's pre-shared key file (an authenticated link)
  double speedup = 1.0;
  bool json = false;
  /// The simulated robot started here refuses ground truth until revealed (--no-ground-truth).
  bool no_ground_truth = false;

  /// --link, --key, --sim (with_sim), --speedup, and --scene and --json (with_scene_and_json; a
  /// command whose --scene means something else, or that adds --json itself, leaves them out).
  void addOptions(CLI::App* c, bool with_sim = true, bool with_scene_and_json = true);
  /// For a command that needs the firmware and its sim endpoint together: --speedup >= 0,
  /// --link and --sim both or neither; `why` says what the sim endpoint is needed for.
  void checkLinkAndSim(const std::string& why) const;
  /// checkLinkAndSim, then the robot (started here when no --link was given), its link and
  /// its sim endpoint (sim_client). Returns true when the simulator was started here (so a
  /// scene may be loaded into it).
  bool openWithSim(const std::string& why);
  /// Starts the simulated robot when no --link was given, then opens the firmware link.
  /// Throws apprentice::Error when either fails.
  link::LinkClient& open();
  /// Starts the simulated robot when no --link was given; opens nothing (for what needs only
  /// the sim endpoint, such as the simulator's cameras).
  void startSimulatorIfNeeded();
  /// The command's scene: --scene, or the demo's table.
  sim::Scene scene() const;
  /// A client of the sim endpoint; `what` says what it is needed for, in the error when there
  /// is none (--link without --sim).
  link::SimClient sim(const std::string& what = "ground-truth object poses");
  /// The scene camera's calibration: the file at `path`, or, for a simulated robot started
  /// here, one made now on the cleared table of `scene` (said on stderr).
  vision::CalibratedCamera calibration(link::SimClient& sim, const std::string& path, const sim::Scene& scene);

  std::unique_ptr<robot::SimProcess> process;
  std::unique_ptr<link::LinkClient> client;
  std::unique_ptr<link::SimClient> sim_client;  ///< opened by openWithSim
};

/// --perception, --calibration and --models of the commands that run with the robot's eyes.
struct PerceptionOptions {
  std::string perception = "vision";
  robot::VisionSetupSources sources;

  void addOptions(CLI::App* c);
  /// Checks before a simulator starts: the --perception value, --calibration / --models only
  /// with vision and readable; with `link_url` (a robot given by --link) and vision, both
  /// files given (teaching would replace the world of that simulator). Returns the perception.
  robot::Perception check(const std::string& link_url = "") const;
};

/// --wrist-refine and --wrist-calibration of the commands that pick with the robot's own eyes.
struct WristRefineOptions {
  bool refine = false;
  std::string calibration_path;

  void addOptions(CLI::App* c);
  /// Checks before a simulator starts: the file, and that the options go with vision.
  void check(bool vision) const;
};

/// The help of the `teach` group, whichever area adds it first.
inline constexpr const char* kTeachHelp = "teaching by showing: objects, demonstrations, tasks (thesis 5.2-5.5)";

/// Comma-separated finite numbers, n_min to n_max of them; what names the option in errors.
std::vector<double> parseList(const std::string& text, const std::string& what, size_t n_min, size_t n_max);

}  // namespace apprentice::cli
