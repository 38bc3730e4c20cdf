// `apprentice fixture record|train|run|eval`: adaptive virtual fixtures from teleoperated
// demonstrations (thesis ch. 2, issue 3). The simulated operator steers the arm through the
// glove; `record` keeps unassisted demonstrations, `train` learns the line states, `run`
// teleoperates once with (or without) the learned fixture, `eval` runs the three
// experiments of section 2.6 with and without it over seeds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>

#include "host/cli/registry.h"
#include "common/error.h"
#include "common/files.h"
#include "host/common/json_out.h"
#include "host/fixture/fixture_model.h"
#include "host/fixture/fixture_training.h"
#include "host/fixture/scenario.h"
#include "host/fixture_robot/fixture_evaluation.h"
#include "host/fixture_robot/run_figures.h"
#include "host/fixture_robot/run_plot.h"
#include "host/fixture_robot/teleop_session.h"

namespace apprentice::cli {
namespace {

namespace fs = std::filesystem;
namespace fr = apprentice::fixture_robot;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

json::Value numOrNull(double v) { return std::isfinite(v) ? json::number(v) : json::null(); }

std::vector<double> vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::vector<Eigen::Vector3d> modelDirections(const fixture::FixtureModel& m) {
  std::vector<Eigen::Vector3d> d;
  for (const auto& s : m.states()) d.emplace_back(s.direction(0), s.direction(1), s.direction(2));
  return d;
}

struct RobotArgs {
  fr::SimRobotOptions o;
  void add(CLI::App* c) {
    c->add_option("--link", o.link_url, "firmware link URL; without it a simulated robot is started");
    c->add_option("--sim", o.sim_url, "sim endpoint URL of that firmware (drives the simulated operator)");
    c->add_option("--speedup", o.speedup, "embedded simulator: sim time per wall time, (0, 20]")
        ->capture_default_str();
  }
};

uint64_t checkedSeed(long long seed) {
  if (seed < 0) throw Error("--seed must be >= 0, got " + std::to_string(seed));
  return static_cast<uint64_t>(seed);
}

json::Value figuresJson(const fr::RunFigures& f, bool fixture) {
  json::Object o;
  json::set(o, "rms_deviation_m", json::number(f.rms_deviation_m));
  json::set(o, "rms_from_followed_m", json::number(f.rms_from_followed_m));
  json::set(o, "max_deviation_m", json::number(f.max_deviation_m));
  json::set(o, "duration_s", json::number(f.duration_s));
  json::set(o, "completed", json::boolean(f.completed));
  json::set(o, "mean_k", json::number(f.mean_k));
  json::set(o, "has_detour", json::boolean(f.has_detour));
  if (f.has_detour) {
    json::Object d;
    json::set(d, "leave_segment", json::number(f.leave_segment));
    json::set(d, "return_segment", f.return_segment >= 0 ? json::number(f.return_segment) : json::null());
    json::set(d, "leave_time_s", numOrNull(f.leave_time_s));
    json::set(d, "return_time_s", numOrNull(f.return_time_s));
    json::set(d, "k_drop_s", fixture ? numOrNull(f.k_drop_s) : json::null());
    json::set(d, "k_drop_within_0_5_s", fixture ? json::boolean(std::isfinite(f.k_drop_s) && f.k_drop_s <= 0.5)
                                                : json::null());
    json::set(d, "release_s", fixture ? numOrNull(f.release_s) : json::null());
    json::set(d, "released_within_0_5_s",
              fixture ? json::boolean(std::isfinite(f.release_s) && f.release_s <= 0.5) : json::null());
    json::set(d, "detour_completed", json::boolean(f.detour_completed));
    json::set(d, "detour_reach_m", numOrNull(f.detour_reach_m));
    json::set(d, "regained", fixture ? json::boolean(f.regained) : json::null());
    json::set(d, "regain_s", fixture ? numOrNull(f.regain_s) : json::null());
    json::set(o, "detour", json::object(d));
  }
  if (!f.state_agreement.empty()) {
    json::set(o, "state_agreement", json::numbers(f.state_agreement));
    json::set(o, "right_states", json::boolean(f.right_states));
  }
  return json::object(o);
}

// ---- record ------------------------------------------------------------------------------
struct RecordArgs {
  std::string scenario, out;
  int demos = 0;
  long long seed = 1;
  bool json = false;
  RobotArgs robot;
};

void runRecord(const RecordArgs& a) {
  if (a.demos < 1 || a.demos > 200) throw Error("--demos must be in [1, 200], got " + std::to_string(a.demos));
  const uint64_t seed = checkedSeed(a.seed);
  if (seed > UINT64_MAX / 1000 - 1) throw Error("--seed is too large");
  const fixture::Scenario sc = fixture::resolveScenario(a.scenario);
  fr::validateSimRobotOptions(a.robot.o);
  std::error_code ec;
  if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec)) throw Error("--out " + a.out + " exists and is not a directory");
  fs::create_directories(a.out, ec);
  if (ec) throw Error("--out " + a.out + ": cannot create directory: " + ec.message());
  fr::SimRobot robot(a.robot.o);
  std::vector<json::Value> demos;
  std::ostringstream t;
  for (int n = 1; n <= a.demos; ++n) {
    fr::TeleopRunOptions o;
    o.scenario = sc;
    o.seed = seed * 1000 + static_cast<uint64_t>(n);
    o.speedup = robot.speedup();
    const fixture::FixtureRun run = fr::runTeleoperation(robot.link(), robot.sim(), o);
    const std::string path = (fs::path(a.out) / ("demo_" + std::to_string(n) + ".pb")).string();
    fr::saveFixtureRun(path, run);
    const fr::RunFigures f = fr::computeRunFigures(run);
    json::Object d;
    json::set(d, "file", json::string(path));
    json::set(d, "seed", json::number(static_cast<double>(o.seed)));
    json::set(d, "samples", json::number(run.samples_size()));
    json::set(d, "duration_s", json::number(f.duration_s));
    json::set(d, "rms_deviation_m", json::number(f.rms_deviation_m));
    json::set(d, "completed", json::boolean(f.completed));
    demos.push_back(json::object(d));
    t << path << ": " << run.samples_size() << " samples, " << fmt("%.1f s", f.duration_s) << ", rms "
      << fmt("%.1f mm", f.rms_deviation_m * 1000) << (f.completed ? "" : "  (operator timed out)") << "\n";
    if (!a.json) std::cerr << "demo " << n << "/" << a.demos << " done\n";
  }
  json::Object o;
  json::set(o, "scenario", json::string(sc.name));
  json::set(o, "demos", json::array(demos));
  emit(a.json, json::print(o), t.str());
}

// ---- train -------------------------------------------------------------------------------
struct TrainArgs {
  std::string dir, out;
  long long seed = 1;
  bool json = false;
};

void runTrain(const TrainArgs& a) {
  const uint64_t seed = checkedSeed(a.seed);
  std::error_code ec;
  if (!fs::is_directory(a.dir, ec)) throw Error(a.dir + ": not a directory of recordings");
  if (a.out.empty()) throw Error("--out: give the model file to write");
  std::vector<std::string> files;
  const fs::path out_abs = fs::absolute(a.out, ec);
  for (const auto& e : fs::directory_iterator(a.dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".pb") continue;
    if (fs::absolute(e.path(), ec) == out_abs) continue;  // an earlier model written into DIR
    files.push_back(e.path().string());
  }
  if (ec) throw Error(a.dir + ": cannot list: " + ec.message());
  std::sort(files.begin(), files.end(), [](const std::string& x, const std::string& y) {
    // demo_2.pb before demo_10.pb
    return x.size() != y.size() ? x.size() < y.size() : x < y;
  });
  if (files.empty()) throw Error(a.dir + ": no recordings (*.pb from `apprentice fixture record`)");
  std::vector<fixture::Demonstration> demos;
  for (const auto& f : files) demos.push_back(fr::runDemonstration(fr::loadFixtureRun(f)));
  fixture::FixtureTrainingOptions to;
  to.seed = seed;
  fixture::FixtureTrainingReport rep;
  fixture::FixtureModel model;
  try {
    model = fixture::trainFixtureModel(demos, to, &rep);
  } catch (const Error& e) {
    throw Error(a.dir + ": " + e.what());
  }
  fixture::saveFixtureModel(a.out, model);
  const int n = model.states_size();
  std::vector<json::Value> states;
  std::ostringstream t;
  t << files.size() << " demonstrations, " << rep.samples << " samples, " << rep.directions << " motion directions\n"
    << n << " states:\n";
  for (int i = 0; i < n; ++i) {
    const auto& s = model.states(i);
    json::Object j;
    json::set(j, "direction", json::numbers({s.direction(0), s.direction(1), s.direction(2)}));
    json::set(j, "samples", json::number(i < static_cast<int>(rep.state_samples.size()) ? rep.state_samples[i] : 0));
    json::set(j, "support_vectors", json::number(s.coefficients_size()));
    states.push_back(json::object(j));
    t << "  state " << i << ": direction (" << fmt("%+.3f", s.direction(0)) << ", " << fmt("%+.3f", s.direction(1))
      << ", " << fmt("%+.3f", s.direction(2)) << "), "
      << (i < static_cast<int>(rep.state_samples.size()) ? rep.state_samples[i] : 0) << " directions, "
      << s.coefficients_size() << " support vectors\n";
  }
  std::vector<json::Value> rows;
  t << "HMM A (row: from, column: to):\n";
  for (int i = 0; i < n; ++i) {
    std::vector<double> r;
    t << " ";
    for (int j = 0; j < n; ++j) {
      r.push_back(model.transition(i * n + j));
      t << " " << fmt("%.3f", model.transition(i * n + j));
    }
    t << "\n";
    rows.push_back(json::numbers(r));
  }
  std::vector<double> pi(model.initial().begin(), model.initial().end());
  t << "pi:";
  for (double p : pi) t << " " << fmt("%.3f", p);
  t << "\nmodel written to " << a.out;
  json::Object o;
  json::set(o, "states", json::array(states));
  json::set(o, "transition", json::array(rows));
  json::set(o, "initial", json::numbers(pi));
  json::set(o, "demonstrations", json::number(static_cast<double>(files.size())));
  json::set(o, "samples", json::number(rep.samples));
  json::set(o, "directions", json::number(rep.directions));
  json::set(o, "baum_welch_iterations", json::number(rep.hmm.iterations));
  json::set(o, "model", json::string(a.out));
  emit(a.json, json::print(o), t.str());
}

// ---- run ---------------------------------------------------------------------------------
struct RunArgs {
  std::string model, scenario, plot, out;
  bool no_fixture = false, json = false;
  long long seed = 1;
  RobotArgs robot;
};

void runRun(const RunArgs& a) {
  const uint64_t seed = checkedSeed(a.seed);
  const fixture::FixtureModel model = fixture::loadFixtureModel(a.model);
  const fixture::Scenario sc = fixture::resolveScenario(a.scenario);
  if (!a.plot.empty() && fs::path(a.plot).extension() != ".png") throw Error("--plot " + a.plot + ": must end in .png");
  if (!a.out.empty() && fs::path(a.out).extension() != ".pb") throw Error("--out " + a.out + ": must end in .pb");
  fr::validateSimRobotOptions(a.robot.o);
  fr::SimRobot robot(a.robot.o);
  fr::TeleopRunOptions o;
  o.scenario = sc;
  o.seed = seed;
  o.model = a.no_fixture ? nullptr : &model;
  o.use_fixture = !a.no_fixture;
  o.speedup = robot.speedup();
  const fixture::FixtureRun run = fr::runTeleoperation(robot.link(), robot.sim(), o);
  if (!a.out.empty()) fr::saveFixtureRun(a.out, run);
  const auto dirs = modelDirections(model);
  const fr::FixtureReplay replay = fr::replayFixture(run, model);
  // With the fixture the estimate is the firmware's (telemetry); without, the host replays
  // what the model would have estimated from the same hand motion (not applied).
  fixture::FixtureRun judged = run;
  if (a.no_fixture)
    for (int i = 0; i < judged.samples_size(); ++i) judged.mutable_samples(i)->set_state(replay.state[i]);
  fr::RunFigures f = fr::computeRunFigures(judged, &dirs);
  const fr::RunFigures applied = fr::computeRunFigures(run, &dirs);
  f.k_drop_s = applied.k_drop_s;
  f.release_s = applied.release_s;
  f.regained = applied.regained;
  f.regain_s = applied.regain_s;
  f.mean_k = applied.mean_k;
  if (!a.plot.empty()) {
    fr::RunPlotInput in;
    in.run = &run;
    in.replay = &replay;
    in.directions = dirs;
    in.hmm_from_firmware = !a.no_fixture;
    in.title = "fixture run: scenario " + sc.name + ", seed " + std::to_string(seed) +
               (a.no_fixture ? ", no fixture" : ", fixture on") + ", rms " + fmt("%.1f mm", f.rms_deviation_m * 1000) +
               ", " + fmt("%.1f s", f.duration_s);
    fr::writeRunPlot(a.plot, in);
  }
  json::Object o2 = figuresJson(f, !a.no_fixture).struct_value();
  std::vector<double> states, ks, ts;
  for (int i = 0; i < judged.samples_size(); ++i) {
    states.push_back(judged.samples(i).state());
    ks.push_back(a.no_fixture ? replay.k[i] : run.samples(i).k());
    ts.push_back(run.samples(i).time_s());
  }
  json::set(o2, "scenario", json::string(sc.name));
  json::set(o2, "seed", json::number(static_cast<double>(seed)));
  json::set(o2, "fixture", json::boolean(!a.no_fixture));
  json::set(o2, "estimate", json::string(a.no_fixture ? "host replay (not applied)" : "firmware telemetry"));
  json::set(o2, "samples", json::number(run.samples_size()));
  json::set(o2, "time_s", json::numbers(ts));
  json::set(o2, "states", json::numbers(states));
  json::set(o2, "k", json::numbers(ks));
  std::vector<json::Value> sd;
  for (const auto& d : dirs) sd.push_back(json::numbers(vec(d)));
  json::set(o2, "state_directions", json::array(sd));
  std::ostringstream t;
  t << "scenario " << sc.name << ", seed " << seed << (a.no_fixture ? ", no fixture" : ", fixture on") << "\n"
    << "rms deviation from the intended path " << fmt("%.1f mm", f.rms_deviation_m * 1000) << " (from the followed "
    << fmt("%.1f mm", f.rms_from_followed_m * 1000) << ", largest " << fmt("%.1f mm", f.max_deviation_m * 1000)
    << "), duration " << fmt("%.2f s", f.duration_s) << ", " << run.samples_size() << " samples"
    << (f.completed ? "" : ", operator timed out") << "\n";
  if (!f.state_agreement.empty()) {
    t << "states per segment " << (f.right_states ? "right" : "WRONG") << ", agreement";
    for (double x : f.state_agreement) t << " " << fmt("%.2f", x);
    t << "\n";
  }
  if (f.has_detour) {
    t << "detour: leaves the line on segment " << f.leave_segment << " at " << fmt("%.2f s", f.leave_time_s);
    if (!a.no_fixture)
      t << ", k <= 0.6 after " << (std::isfinite(f.k_drop_s) ? fmt("%.2f s", f.k_drop_s) : std::string("never"))
        << ", line let go after " << (std::isfinite(f.release_s) ? fmt("%.2f s", f.release_s) : std::string("never"));
    t << ", detour " << (f.detour_completed ? "completed" : "NOT completed");
    if (!a.no_fixture) t << ", fixture " << (f.regained ? "regained after " + fmt("%.2f s", f.regain_s) : "NOT regained");
    t << "\n";
  }
  if (!a.plot.empty()) t << "plot written to " << a.plot << "\n";
  emit(a.json, json::print(o2), t.str());
}

// ---- eval --------------------------------------------------------------------------------
struct EvalArgs {
  int seeds = 20, demos = 5, workers = 2;
  std::vector<std::string> experiments = {"following", "changed", "obstacle"};
  bool json = false;
  RobotArgs robot;
};

void runEval(const EvalArgs& a) {
  fr::EvaluationOptions o;
  o.seeds = a.seeds;
  o.demos = a.demos;
  o.workers = a.workers;
  o.experiments = a.experiments;
  o.robot = a.robot.o;
  o.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  const fr::Evaluation ev = fr::evaluateFixture(o);
  auto pct = [](double x) { return std::isfinite(x) ? fmt("%.0f%%", 100 * x) : std::string("-"); };
  auto mm = [](double x) { return std::isfinite(x) ? fmt("%.1f", 1000 * x) : std::string("-"); };
  auto sec = [](double x) { return std::isfinite(x) ? fmt("%.2f", x) : std::string("-"); };
  std::ostringstream t;
  t << "fixture eval: " << a.seeds << " seeds, " << a.demos << " following demonstrations per seed (one model per seed), "
    << ev.four_state_models << "/" << ev.seeds.size() << " models with 4 states\n";
  char line[400];
  std::snprintf(line, sizeof line, "%-10s %-8s %5s %9s %9s %8s %7s %6s %6s | %8s %8s %7s %7s %7s %8s\n",
                "experiment", "fixture", "runs", "rms mm", "rms(fol)", "dur s", "states", "done", "right", "k drop s",
                "max s", "<=0.5s", "let go", "detour", "regained");
  t << line;
  json::Object o2;
  std::vector<json::Value> rows;
  for (const auto& r : ev.rows) {
    std::snprintf(line, sizeof line, "%-10s %-8s %5d %9s %9s %8s %7s %6s %6s | %8s %8s %7s %7s %7s %8s\n",
                  r.experiment.c_str(), r.fixture ? "on" : "off", r.runs, mm(r.mean_rms_m).c_str(),
                  mm(r.mean_rms_followed_m).c_str(), sec(r.mean_duration_s).c_str(),
                  std::isfinite(r.mean_states) ? fmt("%.2f", r.mean_states).c_str() : "-", pct(r.completed).c_str(),
                  pct(r.right_states).c_str(), sec(r.mean_k_drop_s).c_str(), sec(r.max_k_drop_s).c_str(),
                  pct(r.k_drop_within).c_str(), pct(r.released_within).c_str(), pct(r.detour_done).c_str(),
                  pct(r.regained).c_str());
    t << line;
    json::Object j;
    json::set(j, "experiment", json::string(r.experiment));
    json::set(j, "fixture", json::boolean(r.fixture));
    json::set(j, "runs", json::number(r.runs));
    json::set(j, "failed", json::number(r.failed));
    json::set(j, "mean_rms_deviation_m", numOrNull(r.mean_rms_m));
    json::set(j, "mean_rms_from_followed_m", numOrNull(r.mean_rms_followed_m));
    json::set(j, "mean_duration_s", numOrNull(r.mean_duration_s));
    json::set(j, "mean_states", numOrNull(r.mean_states));
    json::set(j, "completed", numOrNull(r.completed));
    json::set(j, "right_states", numOrNull(r.right_states));
    json::set(j, "mean_k_drop_s", numOrNull(r.mean_k_drop_s));
    json::set(j, "max_k_drop_s", numOrNull(r.max_k_drop_s));
    json::set(j, "k_drop_within_0_5_s", numOrNull(r.k_drop_within));
    json::set(j, "released_within_0_5_s", numOrNull(r.released_within));
    json::set(j, "detour_completed", numOrNull(r.detour_done));
    json::set(j, "regained", numOrNull(r.regained));
    rows.push_back(json::object(j));
  }
  // The comparison the thesis left open: RMS and duration with against without the fixture.
  std::vector<json::Value> cmp;
  for (size_t i = 0; i + 1 < ev.rows.size(); i += 2) {
    const auto& off = ev.rows[i];
    const auto& on = ev.rows[i + 1];
    const double red = 1 - on.mean_rms_m / off.mean_rms_m;
    const double dur = on.mean_duration_s / off.mean_duration_s;
    json::Object j;
    json::set(j, "experiment", json::string(off.experiment));
    json::set(j, "rms_reduction", numOrNull(red));
    json::set(j, "duration_ratio", numOrNull(dur));
    cmp.push_back(json::object(j));
    t << off.experiment << ": the fixture changes the mean RMS deviation by "
      << (std::isfinite(red) ? fmt("%+.0f%%", -100 * red) : std::string("-")) << ", the duration by "
      << (std::isfinite(dur) ? fmt("%+.0f%%", 100 * (dur - 1)) : std::string("-")) << "\n";
  }
  int failed = 0;
  std::vector<json::Value> seeds;
  for (const auto& s : ev.seeds) {
    json::Object j;
    json::set(j, "seed", json::number(s.seed));
    json::set(j, "states", json::number(s.states));
    json::set(j, "error", s.error.empty() ? json::null() : json::string(s.error));
    std::vector<json::Value> runs;
    for (const auto& r : s.runs) {
      json::Object rj = r.error.empty() ? figuresJson(r.figures, r.fixture).struct_value() : json::Object{};
      json::set(rj, "experiment", json::string(r.experiment));
      json::set(rj, "fixture", json::boolean(r.fixture));
      json::set(rj, "operator_seed", json::number(static_cast<double>(r.operator_seed)));
      json::set(rj, "error", r.error.empty() ? json::null() : json::string(r.error));
      if (!r.error.empty()) ++failed;
      runs.push_back(json::object(rj));
    }
    if (!s.error.empty()) ++failed;
    json::set(j, "runs", json::array(runs));
    seeds.push_back(json::object(j));
  }
  t << "wall time " << fmt("%.0f s", ev.wall_s) << (failed ? ", " + std::to_string(failed) + " failed runs" : "");
  json::set(o2, "rows", json::array(rows));
  json::set(o2, "comparison", json::array(cmp));
  json::set(o2, "seeds", json::array(seeds));
  json::set(o2, "seed_count", json::number(a.seeds));
  json::set(o2, "demos", json::number(a.demos));
  json::set(o2, "four_state_models", json::number(ev.four_state_models));
  json::set(o2, "wall_time_s", json::number(ev.wall_s));
  emit(a.json, json::print(o2), t.str());
}

void addFixture(CLI::App& root) {
  CLI::App* fx = subcommandGroup(root, "fixture", "adaptive virtual fixtures from teleoperated demonstrations (ch. 2)");

  auto* rec = fx->add_subcommand("record", "record N unassisted demonstrations by the simulated operator");
  auto ra = std::make_shared<RecordArgs>();
  rec->add_option("--scenario", ra->scenario, "built-in (following, changed, obstacle) or a scenario JSON file")->required();
  rec->add_option("--demos", ra->demos, "number of demonstrations")->required();
  rec->add_option("--out", ra->out, "directory for demo_<n>.pb")->required();
  rec->add_option("--seed", ra->seed, "demo n uses operator seed seed*1000+n")->capture_default_str();
  rec->add_flag("--json", ra->json, "print the result as JSON");
  ra->robot.add(rec);
  rec->callback([ra] { runRecord(*ra); });

  auto* tr = fx->add_subcommand("train", "learn the line states, SVMs and HMM from recordings");
  auto ta = std::make_shared<TrainArgs>();
  tr->add_option("dir", ta->dir, "directory of recordings (*.pb)")->required();
  tr->add_option("--out", ta->out, "model file to write (.pb)")->required();
  tr->add_option("--seed", ta->seed, "seeds the training (K-means, SVM subsets)")->capture_default_str();
  tr->add_flag("--json", ta->json, "print the states as JSON");
  tr->callback([ta] { runTrain(*ta); });

  auto* run = fx->add_subcommand("run", "one teleoperated run with (or without) the learned fixture");
  auto ua = std::make_shared<RunArgs>();
  run->add_option("--model", ua->model, "fixture model (.pb from `fixture train`)")->required();
  run->add_option("--scenario", ua->scenario, "built-in (following, changed, obstacle) or a scenario JSON file")->required();
  run->add_flag("--no-fixture", ua->no_fixture, "teleoperate without the fixture (the model still replays on the host)");
  run->add_option("--seed", ua->seed, "the operator's trial")->capture_default_str();
  run->add_flag("--json", ua->json, "print the figures and per-sample states and k as JSON");
  run->add_option("--plot", ua->plot, "write the fig. 2.8 style plot (PNG)");
  run->add_option("--out", ua->out, "also save the recording (.pb)");
  ua->robot.add(run);
  run->callback([ua] { runRun(*ua); });

  auto* ev = fx->add_subcommand("eval", "the three experiments with and without the fixture over seeds");
  auto ea = std::make_shared<EvalArgs>();
  ev->add_option("--seeds", ea->seeds, "seeds 1..N")->capture_default_str();
  ev->add_option("--demos", ea->demos, "following demonstrations per seed for its model")->capture_default_str();
  ev->add_option("--workers", ea->workers, "simulators at once")->capture_default_str();
  ev->add_option("--experiments", ea->experiments, "scenarios to run (built-in names or files), comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  ev->add_flag("--json", ea->json, "print the table, per-seed runs and the comparison as JSON");
  ea->robot.add(ev);
  ev->callback([ea] { runEval(*ea); });
}

CommandRegistrar reg(addFixture);

}  // namespace
}  // namespace apprentice::cli
