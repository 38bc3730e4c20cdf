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
#include "host/vision/camera_calibration.h"

namespace apprentice::cli {

struct Connection {
  std::string link_url, sim_url, scene_path;
  double speedup = 1.0;
  bool json = false;
  /// The simulated robot started here refuses ground truth until revealed (--no-ground-truth).
  bool no_ground_truth = false;

  /// --link, --sim (with_sim), --scene, --speedup and --json.
  void addOptions(CLI::App* c, bool with_sim = true);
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
};

/// The help of the `teach` group, whichever area adds it first.
inline constexpr const char* kTeachHelp = "teaching by showing: objects, demonstrations, tasks (thesis 5.2-5.5)";

/// Comma-separated finite numbers, n_min to n_max of them; what names the option in errors.
std::vector<double> parseList(const std::string& text, const std::string& what, size_t n_min, size_t n_max);

}  // namespace apprentice::cli
