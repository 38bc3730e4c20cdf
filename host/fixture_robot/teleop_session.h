// One teleoperation run over the link: the simulated operator (sim endpoint
// start_operator) steers the arm through the glove while the firmware teleoperates it,
// optionally shaped by an uploaded virtual-fixture model; the host records the telemetry.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "host/fixture/scenario.h"
#include "host/fixture_robot/run_figures.h"
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"
#include "proto/fixture.pb.h"
#include "proto/fixture_run.pb.h"
#include "proto/sim.pb.h"

namespace apprentice::fixture_robot {

/// Where the robot is: a simulator started here (paced), or a firmware and its sim endpoint
/// given by URL.
struct SimRobotOptions {
  std::string link_url;   ///< firmware link URL; empty: start apprentice-firmware
  std::string sim_url;    ///< its sim endpoint URL (required with link_url)
  std::string key_path;   ///< the link's pre-shared key file; empty: a plain link
  /// Simulated time per wall time of a simulator started here. Host heartbeats are wall
  /// clock and the firmware watchdog counts firmware time, so unpaced runs are refused; 3 is
  /// comfortable on a loaded 2-core machine.
  double speedup = 3.0;
};

/// Checks SimRobotOptions (throws apprentice::Error with a one-line reason).
void validateSimRobotOptions(const SimRobotOptions& o);

/// A connected robot: the link (handshaken) and the sim endpoint, and the simulator process
/// when this started it (stopped on destruction).
class SimRobot {
 public:
  explicit SimRobot(const SimRobotOptions& options);
  link::LinkClient& link() { return *link_; }
  link::SimClient& sim() { return *sim_; }
  double speedup() const { return speedup_; }

 private:
  std::unique_ptr<robot::SimProcess> process_;
  std::unique_ptr<link::LinkClient> link_;
  std::unique_ptr<link::SimClient> sim_;
  double speedup_ = 0;
};

/// One run's settings.
struct TeleopRunOptions {
  fixture::Scenario scenario;           ///< intended path and the path the operator follows
  uint64_t seed = 1;                    ///< the operator's trial
  const fixture::FixtureModel* model = nullptr;  ///< uploaded before the run when given
  bool use_fixture = false;             ///< Teleop use_fixture (needs model)
  unsigned telemetry_hz = 100;          ///< >= 50
  sim::OperatorOptions operator_options;  ///< zero fields: the operator's defaults
  double approach_speed_m_s = 0.15;     ///< CartesianMove to the followed path's start
  double poll_hz = 5;                   ///< get_operator polls per second (wall)
  double wall_timeout_s = 900;          ///< host safety net (wall); the operator's own timeout
                                        ///< is in firmware time
  double speedup = 0;                   ///< recorded in the run (informational)
  /// Firmware link watchdog (firmware ms of host silence that stops a motion) during the
  /// run, restored afterwards; 0 leaves it. The default 250 ms is 83 ms of wall time at
  /// speedup 3, which a loaded 2-core machine can stall the host's heartbeat thread for.
  double watchdog_ms = 1000;
};

/// The firmware's workspace box (its ws.* parameters), read over the link.
fixture::WorkspaceBox readWorkspace(link::LinkClient& link, double timeout_s = 3.0);

/// Runs the scenario once: checks the paths against the firmware's workspace, ends any
/// teleoperation and operator left running, clears latched faults, uploads the model (when
/// given), moves the tool (pointing down) to the followed path's first point, enables
/// Teleop (scale 1, use_fixture), streams telemetry and glove samples, starts the operator
/// with the seed, polls it until done, and turns Teleop off. Throws apprentice::Error on a
/// firmware refusal, a fault during the run, a lost link or the wall timeout.
FixtureRun runTeleoperation(link::LinkClient& link, link::SimClient& sim, const TeleopRunOptions& options);

}  // namespace apprentice::fixture_robot
