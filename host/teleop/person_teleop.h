// Teleoperation by a person at the keyboard and mouse: a window shows the scene camera's view
// with the tool (from the firmware's telemetry), its trail and the scenario's path drawn on
// it; the person's pointer, wheel and keys move a hand (HandInput) whose poses stream to the
// simulated glove (sim request live_glove), and the firmware teleoperates the arm from that
// glove exactly as it does for the simulated operator, with the uploaded virtual fixture when
// one is given. The run is recorded as a FixtureRun, the recording `fixture train` learns from.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "host/fixture/scenario.h"
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/teleop/hand_input.h"
#include "host/vision/camera_calibration.h"
#include "proto/fixture.pb.h"
#include "proto/fixture_run.pb.h"

namespace apprentice::teleop {

/// Throws apprentice::Error with the reason when there is no display to open a window on
/// (DISPLAY unset or empty).
void requireDisplay(const std::string& what);

struct PersonTeleopOptions {
  /// The scenario whose paths are drawn and recorded, and at whose followed path's start the
  /// tool is put before the run; none: the run starts where the tool is.
  std::optional<fixture::Scenario> scenario;
  /// Uploaded before the run; teleoperation then uses the fixture (Teleop use_fixture).
  const fixture::FixtureModel* model = nullptr;
  unsigned telemetry_hz = 100;       ///< telemetry and glove stream rate, a divisor of 1000 in [50, 1000]
  double glove_rate_hz = 50;         ///< live_glove poses sent per second (wall), (0, 200]
  double frame_rate_hz = 10;         ///< camera frames shown per second (wall), (0, 60]
  double approach_speed_m_s = 0.15;  ///< the move to the start, (0, 0.5]
  /// Firmware watchdog during the run (firmware ms without a frame that stops the arm),
  /// restored afterwards; 0 leaves it. 2000 ms keeps a loaded machine's stalls of the host from
  /// stopping the arm (a person's run also renders the camera at every frame).
  double watchdog_ms = 2000;
  double speedup = 0;                ///< the simulator's pacing, recorded in the run
  /// The simulated glove's white sensor noise per axis for the run (sim request
  /// glove_noise_m), in [0, 0.05] m; the simulated operator's default. Negative: leave the
  /// glove's (a board's own default is a tracker's 15 mm).
  double glove_noise_m = 0.001;
  std::string window_title = "apprentice teleop";
  HandInputOptions hand;
  /// Lines for the person (stderr): when the window is live, what was recorded.
  std::function<void(const std::string&)> progress;
};

/// What a person's run did besides the recording.
struct PersonTeleopResult {
  fixture::FixtureRun run;
  int hand_closures = 0;        ///< times the hand was closed
  uint32_t glove_poses = 0;     ///< live_glove poses the simulator took
  uint32_t stale_poses = 0;     ///< of them, ignored as older than the latest
  uint32_t frames_shown = 0;    ///< camera frames drawn in the window
};

/// Runs teleoperation until the person quits (q or Esc, or the window closed): checks the
/// options and the display, ends any simulated operator and teleoperation, clears latched
/// faults, sets the glove's noise, uploads the model, puts the tool (pointing down) at the start, turns the glove
/// stream and Teleop on, and opens the window. A hand-close key also closes the gripper (and
/// opening opens it): the glove's fingers go to the simulator, the jaws follow the command.
/// `camera` is the scene camera's calibration, located in the base frame, for its image
/// size. Throws apprentice::Error on a firmware refusal, a fault or the end of teleoperation
/// during the run, a lost link, a refused live_glove pose or a frame of another size.
PersonTeleopResult runPersonTeleop(link::LinkClient& link, link::SimClient& sim,
                                   const vision::CalibratedCamera& camera, const PersonTeleopOptions& options);

/// The recording of a person's run: the telemetry and glove samples between start_us and
/// end_us (firmware time), the scenario's paths or, without one, the tool's first and last
/// point as the path, seed 0, completed (the person ended it). Throws apprentice::Error when
/// fewer than two telemetry samples fall in the run.
fixture::FixtureRun personRun(const std::vector<link::Telemetry>& telemetry, const std::vector<link::GloveSample>& glove,
                              uint64_t start_us, uint64_t end_us, const std::optional<fixture::Scenario>& scenario,
                              bool use_fixture, double speedup);

}  // namespace apprentice::teleop
