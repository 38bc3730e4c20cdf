// `apprentice fixture eval` (thesis 2.6): the three experiments (following,
// changed, obstacle), each with and without the fixture, over seeds. Each seed trains its
// own model on `demos` unassisted `following` demonstrations by the simulated operator, then
// runs every experiment twice with the same operator trial (seed): fixture on and off.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "host/fixture_robot/run_figures.h"
#include "host/fixture_robot/teleop_session.h"
#include "proto/fixture_report.pb.h"

namespace apprentice::fixture_robot {

using fixture::FixtureComparison;
using fixture::FixtureEvalReport;
using fixture::FixtureEvalRow;
using fixture::FixtureEvalRun;
using fixture::FixtureEvalSeed;

/// The settings of `fixture eval`; evaluateFixture() checks them.
struct EvaluationOptions {
  int seeds = 20;                 ///< how many seeds
  int demos = 5;                  ///< training demonstrations per seed
  int workers = 2;                ///< simulators run at once (1 when attached by URL)
  SimRobotOptions robot;          ///< where to run
  unsigned telemetry_hz = 100;    ///< telemetry rate of the runs (Hz)
  /// The experiments: built-in scenario names or scenario files.
  std::vector<std::string> experiments = {"following", "changed", "obstacle"};
  /// What the models are trained on: demonstrations of this scenario (a name or a file).
  std::string training = "following";
  /// Scenarios given as they are: when not empty, they replace `experiments` and `training`
  /// (the first is trained on).
  std::vector<fixture::Scenario> scenarios;
  /// The simulated operator of every demonstration and run (absent fields: its defaults).
  sim::OperatorOptions operator_options;
  int first_seed = 1;             ///< seeds first_seed .. first_seed + seeds - 1
  /// Called (from worker threads, serialized) with one line per finished run.
  std::function<void(const std::string&)> progress;
};

/// One experiment run of one seed.
struct ExperimentRun {
  int seed = 0;                ///< the evaluation seed
  std::string experiment;      ///< scenario name
  bool fixture = false;        ///< run with the fixture
  uint64_t operator_seed = 0;  ///< the operator's trial
  RunFigures figures;          ///< with the model's state directions
  std::string error;  ///< non-empty: the run failed (figures unset)
};

/// One seed: its model and runs.
struct SeedResult {
  int seed = 0;                     ///< from 1
  int states = 0;                   ///< line states the training found
  std::vector<Eigen::Vector3d> directions;  ///< their directions
  std::string error;                ///< non-empty: recording or training failed
  std::vector<ExperimentRun> runs;
};

/// Means over the seeds for one experiment with or without the fixture.
struct EvaluationRow {
  std::string experiment;        ///< scenario name
  bool fixture = false;          ///< runs with the fixture
  int runs = 0;                  ///< runs that gave figures
  int failed = 0;                ///< runs that threw
  double mean_rms_m = NAN;       ///< mean RMS deviation from the intended path
  double mean_rms_followed_m = NAN;  ///< the same from the followed path
  double mean_duration_s = NAN;
  double mean_states = NAN;      ///< states of the models used
  double completed = NAN;        ///< share of runs the operator completed
  double right_states = NAN;     ///< share with the right state per segment (no detour)
  // Detour runs (obstacle) with the fixture:
  double mean_k_drop_s = NAN;    ///< mean time from leaving the line to k <= 0.6 (runs where it fell)
  double max_k_drop_s = NAN;     ///< the slowest of those
  double k_drop_within = NAN;    ///< share with k <= 0.6 within 0.5 s
  double released_within = NAN;  ///< share where the fixture let go of the line within 0.5 s
                                 ///< (RunFigures::release_s)
  double detour_done = NAN;      ///< share where the detour was completed
  double regained = NAN;         ///< share where k >= 0.7 again after the detour
};

/// What an evaluation found.
struct Evaluation {
  std::vector<SeedResult> seeds;      ///< in seed order
  std::vector<EvaluationRow> rows;    ///< per experiment: fixture off, then on
  int four_state_models = 0;          ///< seeds whose model has exactly 4 states
  double wall_s = 0;                  ///< wall time of the evaluation (s)
};

/// Runs the evaluation. Throws apprentice::Error on bad options or when no simulator starts;
/// failures of single runs are recorded, not thrown.
Evaluation evaluateFixture(const EvaluationOptions& options);

/// Runs the evaluation (evaluateFixture) and returns its report.
FixtureEvalReport runFixtureEvaluation(const EvaluationOptions& options);

/// The report of an evaluation: its rows, with against without the fixture per experiment,
/// and every seed's runs; seed_count and demos are the options'.
FixtureEvalReport evaluationReport(const Evaluation& evaluation, const EvaluationOptions& options);

/// The rows of an evaluation from its seeds (exposed for tests).
std::vector<EvaluationRow> summarizeEvaluation(const std::vector<SeedResult>& seeds,
                                               const std::vector<std::string>& experiments);

}  // namespace apprentice::fixture_robot
