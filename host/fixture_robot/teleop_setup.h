// What every teleoperation run over the link does around it, whoever the operator is (the
// simulated one of teleop_session.h or a person at `apprentice teleop`): commands and
// parameters with the firmware's refusal as the error, the link watchdog raised for the run
// and restored after it, and the arm readied: latched faults cleared, the fixture model
// uploaded, the tool pointing down at the run's start.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "host/link/link_client.h"
#include "host/robot/robot.h"
#include "proto/fixture.pb.h"
#include "proto/fixture_run.pb.h"

namespace apprentice::fixture_robot {

/// Sends a command; throws apprentice::Error "<what> refused by the firmware: ..." unless OK.
void commandOk(link::LinkClient& link, const link::Envelope& command, const std::string& what);
/// Reads a firmware parameter (throws when the firmware has none or does not answer).
float getParam(link::LinkClient& link, const std::string& name, double timeout_s = 3.0);
/// Sets a firmware parameter for now (not persisted).
void setParam(link::LinkClient& link, const std::string& name, float value);
/// Teleop on (scale 1, with or without the fixture) or off.
void setTeleop(link::LinkClient& link, bool enable, bool use_fixture);
/// The latest fault's code and detail, or "no fault message".
std::string latestFaultText(link::LinkClient& link);

/// The firmware's link watchdog (watchdog_ms) at ms while this lives, the old value back
/// afterwards; ms = 0 leaves it.
class WatchdogOverride {
 public:
  WatchdogOverride(link::LinkClient& link, double ms);
  ~WatchdogOverride();
  WatchdogOverride(const WatchdogOverride&) = delete;
  WatchdogOverride& operator=(const WatchdogOverride&) = delete;

 private:
  link::LinkClient& link_;
  float old_ms_ = 0;
  bool set_ = false;
};

/// Readies the arm for a run: clears latched faults, uploads `model` when given, and moves
/// the tool, pointing down with its jaws' heading kept, to start_m at approach_speed_m_s.
void readyArm(link::LinkClient& link, robot::Robot& arm, const fixture::FixtureModel* model,
              const Eigen::Vector3d& start_m, double approach_speed_m_s);

/// A run's recording from what the link brought: the telemetry samples between firmware times
/// t0 and t1 (time since t0, the tool, and with the fixture its state, k and probabilities;
/// without, state -1 and k 0.5) and the back-of-hand glove samples of the same span, each in
/// time order (samples going back in time are left out).
void addRunSamples(fixture::FixtureRun& run, const std::vector<link::Telemetry>& telemetry,
                   const std::vector<link::GloveSample>& glove, uint64_t t0_us, uint64_t t1_us, bool use_fixture);

}  // namespace apprentice::fixture_robot
