#include "host/fixture_robot/fixture_experiment.h"

#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "host/common/report_values.h"
#include "host/fixture/fixture_model.h"
#include "host/fixture/scenario.h"
#include "host/fixture_robot/run_figures.h"
#include "host/fixture_robot/run_plot.h"

namespace apprentice::fixture_robot {

namespace fs = std::filesystem;

uint64_t checkedSeed(int64_t seed, uint64_t max) {
  if (seed < 0) throw Error("--seed must be >= 0, got " + std::to_string(seed));
  if (static_cast<uint64_t>(seed) > max) throw Error("--seed must be at most " + std::to_string(max));
  return static_cast<uint64_t>(seed);
}

namespace {

std::string mm(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", 1000 * m);
  return b;
}

}  // namespace

FixtureRunReport runFixtureExperiment(const FixtureRunOptions& a) {
  const uint64_t seed = checkedSeed(a.seed);
  const fixture::FixtureModel model = fixture::loadFixtureModel(a.model);
  const fixture::Scenario sc = fixture::resolveScenario(a.scenario);
  if (!a.plot.empty() && fs::path(a.plot).extension() != ".png") throw Error("--plot " + a.plot + ": must end in .png");
  if (!a.out.empty() && fs::path(a.out).extension() != ".pb") throw Error("--out " + a.out + ": must end in .pb");
  validateSimRobotOptions(a.robot);
  SimRobot robot(a.robot);
  TeleopRunOptions o;
  o.scenario = sc;
  o.seed = seed;
  o.model = a.use_fixture ? &model : nullptr;
  o.use_fixture = a.use_fixture;
  o.operator_options = a.operator_options;
  o.speedup = robot.speedup();
  const FixtureRun run = runTeleoperation(robot.link(), robot.sim(), o);
  if (!a.out.empty()) saveFixtureRun(a.out, run);
  const std::vector<Eigen::Vector3d> dirs = stateDirections(model);
  const FixtureReplay replay = replayFixture(run, model);
  // With the fixture the estimate is the firmware's (telemetry); without, the host replays
  // what the model would have estimated from the same hand motion (not applied).
  FixtureRun judged = run;
  if (!a.use_fixture)
    for (int i = 0; i < judged.samples_size(); ++i) judged.mutable_samples(i)->set_state(replay.state[i]);
  RunFigures f = computeRunFigures(judged, &dirs);
  const RunFigures applied = computeRunFigures(run, &dirs);
  f.k_drop_s = applied.k_drop_s;
  f.release_s = applied.release_s;
  f.regained = applied.regained;
  f.regain_s = applied.regain_s;
  f.mean_k = applied.mean_k;
  if (!a.plot.empty()) {
    RunPlotInput in;
    in.run = &run;
    in.replay = &replay;
    in.directions = dirs;
    in.hmm_from_firmware = a.use_fixture;
    char dur[32];
    std::snprintf(dur, sizeof dur, "%.1f s", f.duration_s);
    in.title = "fixture run: scenario " + sc.name + ", seed " + std::to_string(seed) +
               (a.use_fixture ? ", fixture on" : ", no fixture") + ", rms " + mm(f.rms_deviation_m) + ", " + dur;
    writeRunPlot(a.plot, in);
  }
  FixtureRunReport r;
  *r.mutable_figures() = figuresReport(f, a.use_fixture);
  r.set_scenario(sc.name);
  r.set_seed(static_cast<uint32_t>(seed));
  r.set_fixture(a.use_fixture);
  r.set_estimate(a.use_fixture ? "firmware telemetry" : "host replay (not applied)");
  r.set_samples(static_cast<uint32_t>(run.samples_size()));
  for (int i = 0; i < judged.samples_size(); ++i) {
    r.add_time_s(run.samples(i).time_s());
    r.add_states(judged.samples(i).state());
    r.add_k(a.use_fixture ? run.samples(i).k() : replay.k[i]);
  }
  std::vector<std::vector<double>> directions;
  for (const auto& d : dirs) directions.push_back({d.x(), d.y(), d.z()});
  *r.mutable_state_directions() = report::numberRows(directions);
  return r;
}

}  // namespace apprentice::fixture_robot
