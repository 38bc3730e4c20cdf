// `apprentice fixture run`: one teleoperated run by the simulated operator over the link,
// with the learned virtual fixture or without it (the model then replays on the host what
// it would have estimated), its figures and optionally the fig. 2.8 plot.
#pragma once
#include <cstdint>
#include <string>

#include "host/fixture_robot/teleop_session.h"
#include "proto/fixture_report.pb.h"

namespace apprentice::fixture_robot {

using fixture::FixtureRunReport;

/// A `--seed` option checked: in [0, max]; throws apprentice::Error naming it otherwise.
/// Seeds a report prints are 32-bit (proto/report.proto).
uint64_t checkedSeed(int64_t seed, uint64_t max = UINT32_MAX);

/// The settings of `fixture run`; runFixtureExperiment() checks them.
struct FixtureRunOptions {
  std::string model;         ///< fixture model file (.pb from `fixture train`)
  std::string scenario;      ///< built-in scenario name or scenario JSON file
  bool use_fixture = true;   ///< false: teleoperate without the fixture
  int64_t seed = 1;          ///< the operator's trial, in [0, 2^32 - 1]
  std::string plot;          ///< write the fig. 2.8 plot here (.png); empty: none
  std::string out;           ///< also save the recording here (.pb); empty: not
  SimRobotOptions robot;     ///< where to run
  sim::OperatorOptions operator_options;  ///< the simulated operator (absent fields: defaults)
};

/// Runs the scenario once and returns its figures. With the fixture the per-sample states
/// and k are the firmware's (telemetry); without, the model's host replay over the same hand
/// motion, and the fixture's own detour figures are null. Throws apprentice::Error on bad
/// options or files (naming them) and when the run fails.
FixtureRunReport runFixtureExperiment(const FixtureRunOptions& options);

}  // namespace apprentice::fixture_robot
