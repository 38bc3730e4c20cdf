// `apprentice fixture record|train|run|eval`: adaptive virtual fixtures from teleoperated
// demonstrations (thesis ch. 2). The simulated operator steers the arm through the glove;
// `record` keeps unassisted demonstrations, `train` learns the line states, `run`
// teleoperates once with (or without) the learned fixture, `eval` runs the three
// experiments of section 2.6 with and without it over seeds (host/fixture_robot).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>

#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "common/error.h"
#include "common/files.h"
#include "host/common/report_values.h"
#include "host/fixture/fixture_model.h"
#include "host/fixture/fixture_training.h"
#include "host/fixture/scenario.h"
#include "host/fixture_robot/fixture_evaluation.h"
#include "host/fixture_robot/fixture_experiment.h"
#include "host/fixture_robot/operator_family.h"
#include "host/fixture_robot/run_figures.h"
#include "host/fixture_robot/teleop_session.h"
#include "proto/fixture_report.pb.h"

namespace apprentice::cli {
namespace {

namespace fs = std::filesystem;
namespace fr = apprentice::fixture_robot;
using namespace apprentice::fixture;
using report::figure;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

void addRobotOptions(CLI::App* c, fr::SimRobotOptions& o) {
  c->add_option("--link", o.link_url, "firmware link URL; without it a simulated robot is started");
  c->add_option("--key", o.key_path, "pre-shared link key file (hex, mode 0600): authenticate the link");
  c->add_option("--sim", o.sim_url, "sim endpoint URL of that firmware (drives the simulated operator)");
  c->add_option("--speedup", o.speedup, "embedded simulator: sim time per wall time, (0, 20]")->capture_default_str();
}

// The simulated operator of `--operator FILE.json`: OperatorOptions in protobuf's JSON
// mapping (unknown keys and wrong types are refused by the parser; ranges by the simulator,
// which names the field).
sim::OperatorOptions loadOperator(const std::string& path) {
  sim::OperatorOptions o;
  if (path.empty()) return o;
  readJsonFile(path, o);
  const auto* d = o.GetDescriptor();
  const auto* r = o.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const auto* f = d->field(i);
    if (r->HasField(o, f) && !std::isfinite(r->GetDouble(o, f)))
      throw Error(path + ": " + f->name() + " is not a finite number");
  }
  return o;
}

std::string operatorHelp() {
  return "the simulated operator: OperatorOptions as JSON, e.g. {\"glove_noise_m\": 0.02, "
         "\"adaptation_time_s\": 0} (docs/operator.md)";
}

// ---- record ------------------------------------------------------------------------------
struct RecordArgs {
  std::string scenario, out, operator_file;
  int demos = 0;
  long long seed = 1;
  bool json = false;
  fr::SimRobotOptions robot;
};

void runRecord(const RecordArgs& a) {
  if (a.demos < 1 || a.demos > 200) throw Error("--demos must be in [1, 200], got " + std::to_string(a.demos));
  // Demo n's operator seed, seed * 1000 + n, is a 32-bit number in the report.
  const uint64_t seed = fr::checkedSeed(a.seed, (UINT32_MAX - 200) / 1000);
  const Scenario sc = resolveScenario(a.scenario);
  fr::validateSimRobotOptions(a.robot);
  const sim::OperatorOptions person = loadOperator(a.operator_file);
  std::error_code ec;
  if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec)) throw Error("--out " + a.out + " exists and is not a directory");
  fs::create_directories(a.out, ec);
  if (ec) throw Error("--out " + a.out + ": cannot create directory: " + ec.message());
  fr::SimRobot robot(a.robot);
  FixtureRecordReport r;
  r.set_scenario(sc.name);
  std::ostringstream t;
  for (int n = 1; n <= a.demos; ++n) {
    fr::TeleopRunOptions o;
    o.scenario = sc;
    o.seed = seed * 1000 + static_cast<uint64_t>(n);
    o.operator_options = person;
    o.speedup = robot.speedup();
    const FixtureRun run = fr::runTeleoperation(robot.link(), robot.sim(), o);
    const std::string path = (fs::path(a.out) / ("demo_" + std::to_string(n) + ".pb")).string();
    fr::saveFixtureRun(path, run);
    const fr::RunFigures f = fr::computeRunFigures(run);
    RecordedDemo* d = r.add_demos();
    d->set_file(path);
    d->set_seed(static_cast<uint32_t>(o.seed));
    d->set_samples(static_cast<uint32_t>(run.samples_size()));
    d->set_duration_s(f.duration_s);
    d->set_rms_deviation_m(f.rms_deviation_m);
    d->set_completed(f.completed);
    t << path << ": " << run.samples_size() << " samples, " << fmt("%.1f s", f.duration_s) << ", rms "
      << fmt("%.1f mm", f.rms_deviation_m * 1000) << (f.completed ? "" : "  (operator timed out)") << "\n";
    if (!a.json) std::cerr << "demo " << n << "/" << a.demos << " done\n";
  }
  printReport(r, a.json, t.str());
}

// ---- train -------------------------------------------------------------------------------
struct TrainArgs {
  std::string dir, out;
  long long seed = 1;
  bool json = false;
};

void runTrain(const TrainArgs& a) {
  const uint64_t seed = fr::checkedSeed(a.seed, INT64_MAX);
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
  std::vector<Demonstration> demos;
  for (const auto& f : files) demos.push_back(fr::runDemonstration(fr::loadFixtureRun(f)));
  FixtureTrainingOptions to;
  to.seed = seed;
  FixtureTrainingReport rep;
  FixtureModel model;
  try {
    model = trainFixtureModel(demos, to, &rep);
  } catch (const Error& e) {
    throw Error(a.dir + ": " + e.what());
  }
  saveFixtureModel(a.out, model);
  const int n = model.states_size();
  FixtureTrainReport r;
  std::ostringstream t;
  t << files.size() << " demonstrations, " << rep.samples << " samples, " << rep.directions << " motion directions\n"
    << n << " states:\n";
  for (int i = 0; i < n; ++i) {
    const auto& s = model.states(i);
    const int samples = i < static_cast<int>(rep.state_samples.size()) ? rep.state_samples[i] : 0;
    TrainedState* j = r.add_states();
    j->add_direction(s.direction(0));
    j->add_direction(s.direction(1));
    j->add_direction(s.direction(2));
    j->set_samples(static_cast<uint32_t>(samples));
    j->set_support_vectors(static_cast<uint32_t>(s.coefficients_size()));
    t << "  state " << i << ": direction (" << fmt("%+.3f", s.direction(0)) << ", " << fmt("%+.3f", s.direction(1))
      << ", " << fmt("%+.3f", s.direction(2)) << "), " << samples << " directions, " << s.coefficients_size()
      << " support vectors\n";
  }
  std::vector<std::vector<double>> rows(static_cast<size_t>(n));
  t << "HMM A (row: from, column: to):\n";
  for (int i = 0; i < n; ++i) {
    t << " ";
    for (int j = 0; j < n; ++j) {
      rows[static_cast<size_t>(i)].push_back(model.transition(i * n + j));
      t << " " << fmt("%.3f", model.transition(i * n + j));
    }
    t << "\n";
  }
  *r.mutable_transition() = report::numberRows(rows);
  r.mutable_initial()->Assign(model.initial().begin(), model.initial().end());
  t << "pi:";
  for (double p : model.initial()) t << " " << fmt("%.3f", p);
  t << "\nmodel written to " << a.out;
  r.set_demonstrations(static_cast<uint32_t>(files.size()));
  r.set_samples(static_cast<uint32_t>(rep.samples));
  r.set_directions(static_cast<uint32_t>(rep.directions));
  r.set_baum_welch_iterations(static_cast<uint32_t>(rep.hmm.iterations));
  r.set_model(a.out);
  printReport(r, a.json, t.str());
}

// ---- run ---------------------------------------------------------------------------------
std::string runText(const FixtureRunReport& r) {
  const RunFiguresReport& f = r.figures();
  std::ostringstream t;
  t << "scenario " << r.scenario() << ", seed " << r.seed() << (r.fixture() ? ", fixture on" : ", no fixture") << "\n"
    << "rms deviation from the intended path " << fmt("%.1f mm", f.rms_deviation_m() * 1000) << " (from the followed "
    << fmt("%.1f mm", f.rms_from_followed_m() * 1000) << ", largest " << fmt("%.1f mm", f.max_deviation_m() * 1000)
    << "), duration " << fmt("%.2f s", f.duration_s()) << ", " << r.samples() << " samples"
    << (f.completed() ? "" : ", operator timed out") << "\n";
  if (f.has_agreement()) {
    t << "states per segment " << (f.agreement().right_states() ? "right" : "WRONG") << ", agreement";
    for (double x : f.agreement().state_agreement()) t << " " << fmt("%.2f", x);
    t << "\n";
  }
  if (f.has_detour()) {
    const DetourReport& d = f.detour_figures().detour();
    auto seconds = [](bool has, const google::protobuf::DoubleValue& v) {
      return has ? fmt("%.2f s", v.value()) : std::string("never");
    };
    t << "detour: leaves the line on segment " << d.leave_segment() << " at "
      << fmt("%.2f s", figure(d.has_leave_time_s(), d.leave_time_s()));
    if (r.fixture())
      t << ", k <= 0.6 after " << seconds(d.has_k_drop_s(), d.k_drop_s()) << ", line let go after "
        << seconds(d.has_release_s(), d.release_s());
    t << ", detour " << (d.detour_completed() ? "completed" : "NOT completed");
    if (r.fixture())
      t << ", fixture " << (d.regained().value() ? "regained after " + seconds(d.has_regain_s(), d.regain_s()) : "NOT regained");
    t << "\n";
  }
  return t.str();
}

struct RunArgs {
  fr::FixtureRunOptions options;
  std::string operator_file;
  bool no_fixture = false, json = false;
};

void runRun(const RunArgs& a) {
  fr::FixtureRunOptions o = a.options;
  o.use_fixture = !a.no_fixture;
  o.operator_options = loadOperator(a.operator_file);
  const FixtureRunReport r = fr::runFixtureExperiment(o);
  printReport(r, a.json, runText(r) + (o.plot.empty() ? "" : "plot written to " + o.plot + "\n"));
}

// ---- eval --------------------------------------------------------------------------------
std::string evalText(const FixtureEvalReport& ev) {
  auto pct = [](bool has, const google::protobuf::DoubleValue& x) {
    return has ? fmt("%.0f%%", 100 * x.value()) : std::string("-");
  };
  auto mm = [](bool has, const google::protobuf::DoubleValue& x) {
    return has ? fmt("%.1f", 1000 * x.value()) : std::string("-");
  };
  auto sec = [](bool has, const google::protobuf::DoubleValue& x) {
    return has ? fmt("%.2f", x.value()) : std::string("-");
  };
  std::ostringstream t;
  t << "fixture eval: " << ev.seed_count() << " seeds, " << ev.demos()
    << " following demonstrations per seed (one model per seed), " << ev.four_state_models() << "/"
    << ev.seeds_size() << " models with 4 states\n";
  char line[400];
  std::snprintf(line, sizeof line, "%-10s %-8s %5s %9s %9s %8s %7s %6s %6s | %8s %8s %7s %7s %7s %8s\n",
                "experiment", "fixture", "runs", "rms mm", "rms(fol)", "dur s", "states", "done", "right", "k drop s",
                "max s", "<=0.5s", "let go", "detour", "regained");
  t << line;
  for (const auto& r : ev.rows()) {
    std::snprintf(line, sizeof line, "%-10s %-8s %5u %9s %9s %8s %7s %6s %6s | %8s %8s %7s %7s %7s %8s\n",
                  r.experiment().c_str(), r.fixture() ? "on" : "off", r.runs(),
                  mm(r.has_mean_rms_deviation_m(), r.mean_rms_deviation_m()).c_str(),
                  mm(r.has_mean_rms_from_followed_m(), r.mean_rms_from_followed_m()).c_str(),
                  sec(r.has_mean_duration_s(), r.mean_duration_s()).c_str(),
                  sec(r.has_mean_states(), r.mean_states()).c_str(), pct(r.has_completed(), r.completed()).c_str(),
                  pct(r.has_right_states(), r.right_states()).c_str(),
                  sec(r.has_mean_k_drop_s(), r.mean_k_drop_s()).c_str(),
                  sec(r.has_max_k_drop_s(), r.max_k_drop_s()).c_str(),
                  pct(r.has_k_drop_within_0_5_s(), r.k_drop_within_0_5_s()).c_str(),
                  pct(r.has_released_within_0_5_s(), r.released_within_0_5_s()).c_str(),
                  pct(r.has_detour_completed(), r.detour_completed()).c_str(),
                  pct(r.has_regained(), r.regained()).c_str());
    t << line;
  }
  for (const auto& c : ev.comparison())
    t << c.experiment() << ": the fixture changes the mean RMS deviation by "
      << (c.has_rms_reduction() ? fmt("%+.0f%%", -100 * c.rms_reduction().value()) : std::string("-"))
      << ", the duration by "
      << (c.has_duration_ratio() ? fmt("%+.0f%%", 100 * (c.duration_ratio().value() - 1)) : std::string("-")) << "\n";
  int failed = 0;
  for (const auto& s : ev.seeds()) {
    failed += s.has_error() ? 1 : 0;
    for (const auto& r : s.runs()) failed += r.has_error() ? 1 : 0;
  }
  t << "wall time " << fmt("%.0f s", ev.wall_time_s()) << (failed ? ", " + std::to_string(failed) + " failed runs" : "");
  return t.str();
}

std::string operatorsText(const FixtureEvalReport& ev) {
  auto pct = [](bool has, const google::protobuf::DoubleValue& x) {
    return has ? fmt("%+.1f%%", -100 * x.value()) : std::string("-");
  };
  auto mm = [](bool has, const google::protobuf::DoubleValue& x) {
    return has ? fmt("%.1f", 1000 * x.value()) : std::string("-");
  };
  auto num = [](bool has, const google::protobuf::DoubleValue& x, const char* f) {
    return has ? fmt(f, x.value()) : std::string("-");
  };
  std::ostringstream t;
  char line[300];
  std::snprintf(line, sizeof line, "%-34s %9s %9s %8s %8s %7s %7s %7s\n", "operator", "rms off", "rms on", "change",
                "dur on/off", "states", "4-state", "raised");
  t << line;
  for (const auto& o : ev.operators()) {
    std::snprintf(line, sizeof line, "%-34s %9s %9s %8s %8s %7s %4u/%-2u %7u%s\n", o.name().c_str(),
                  mm(o.has_rms_without_m(), o.rms_without_m()).c_str(), mm(o.has_rms_with_m(), o.rms_with_m()).c_str(),
                  pct(o.has_reduction(), o.reduction()).c_str(),
                  num(o.has_duration_ratio(), o.duration_ratio(), "%.2f").c_str(),
                  num(o.has_states_found(), o.states_found(), "%.2f").c_str(), o.four_state_models(), o.models(),
                  o.raised(), o.failed_runs() ? (" (" + std::to_string(o.failed_runs()) + " failed)").c_str() : "");
    t << line;
  }
  t << "(rms in mm, means over paths and seeds; change: the fixture's change of the RMS deviation)\n";
  return t.str();
}

struct EvalArgs {
  fr::EvaluationOptions options;
  std::string operator_file;
  int seeds = -1;  // not given
  bool family = false, json = false;
};

void runEval(const EvalArgs& a) {
  fr::EvaluationOptions o = a.options;
  o.seeds = a.seeds >= 0 ? a.seeds : a.family ? 3 : 20;
  o.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  if (a.family) {
    if (!a.operator_file.empty()) throw Error("--family runs the family's own operators: leave out --operator");
    const FixtureEvalReport r = fr::evaluateOperatorFamily(o);
    printReport(r, a.json,
                "fixture eval --family: " + std::to_string(r.seed_count()) + " seeds from " + std::to_string(o.first_seed) +
                    ", paths family_a and family_b, " + std::to_string(r.demos()) +
                    " demonstrations per model\n" + operatorsText(r) + "wall time " + fmt("%.0f s", r.wall_time_s()));
    return;
  }
  o.operator_options = loadOperator(a.operator_file);
  const fr::Evaluation ev = fr::evaluateFixture(o);
  FixtureEvalReport r = fr::evaluationReport(ev, o);
  if (!a.operator_file.empty()) *r.add_operators() = fr::operatorRow(a.operator_file, o.operator_options, ev);
  printReport(r, a.json, evalText(r) + (a.operator_file.empty() ? "" : "\n" + operatorsText(r)));
}

void recordOptions(CLI::App* c, RecordArgs& a) {
  c->add_option("--scenario", a.scenario, "built-in (following, changed, obstacle) or a scenario JSON file")->required();
  c->add_option("--demos", a.demos, "number of demonstrations")->required();
  c->add_option("--out", a.out, "directory for demo_<n>.pb")->required();
  c->add_option("--seed", a.seed, "demo n uses operator seed seed*1000+n")->capture_default_str();
  c->add_option("--operator", a.operator_file, operatorHelp());
  c->add_flag("--json", a.json, "print the result as JSON");
  addRobotOptions(c, a.robot);
}

void trainOptions(CLI::App* c, TrainArgs& a) {
  c->add_option("dir", a.dir, "directory of recordings (*.pb)")->required();
  c->add_option("--out", a.out, "model file to write (.pb)")->required();
  c->add_option("--seed", a.seed, "seeds the training (K-means, SVM subsets)")->capture_default_str();
  c->add_flag("--json", a.json, "print the states as JSON");
}

void runOptions(CLI::App* c, RunArgs& a) {
  c->add_option("--model", a.options.model, "fixture model (.pb from `fixture train`)")->required();
  c->add_option("--scenario", a.options.scenario, "built-in (following, changed, obstacle) or a scenario JSON file")
      ->required();
  c->add_flag("--no-fixture", a.no_fixture, "teleoperate without the fixture (the model still replays on the host)");
  c->add_option("--seed", a.options.seed, "the operator's trial")->capture_default_str();
  c->add_flag("--json", a.json, "print the figures and per-sample states and k as JSON");
  c->add_option("--plot", a.options.plot, "write the fig. 2.8 style plot (PNG)");
  c->add_option("--out", a.options.out, "also save the recording (.pb)");
  c->add_option("--operator", a.operator_file, operatorHelp());
  addRobotOptions(c, a.options.robot);
}

void evalOptions(CLI::App* c, EvalArgs& a) {
  fr::EvaluationOptions& o = a.options;
  c->add_option("--seeds", a.seeds, "how many seeds (default 20; 3 with --family)");
  c->add_option("--first-seed", o.first_seed, "the first seed")->capture_default_str();
  c->add_option("--operator", a.operator_file, operatorHelp());
  c->add_flag("--family", a.family,
              "the operator family of docs/operator.md on its two paths (default seeds: 3)");
  c->add_option("--demos", o.demos, "following demonstrations per seed for its model")->capture_default_str();
  c->add_option("--workers", o.workers, "simulators at once")->capture_default_str();
  c->add_option("--experiments", o.experiments, "scenarios to run (built-in names or files), comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  c->add_flag("--json", a.json, "print the table, per-seed runs and the comparison as JSON");
  addRobotOptions(c, o.robot);
}

// Subcommand `name` of parent: `options` adds its options to an Args of its own, which `run`
// gets when the command runs.
template <class Args>
void addCommand(CLI::App* parent, const char* name, const char* help, void (*options)(CLI::App*, Args&),
                void (*run)(const Args&)) {
  auto args = std::make_shared<Args>();
  CLI::App* c = parent->add_subcommand(name, help);
  options(c, *args);
  c->callback([args, run] { run(*args); });
}

void addFixture(CLI::App& root) {
  CLI::App* fx = subcommandGroup(root, "fixture", "adaptive virtual fixtures from teleoperated demonstrations (ch. 2)");
  addCommand<RecordArgs>(fx, "record", "record N unassisted demonstrations by the simulated operator", recordOptions,
                         runRecord);
  addCommand<TrainArgs>(fx, "train", "learn the line states, SVMs and HMM from recordings", trainOptions, runTrain);
  addCommand<RunArgs>(fx, "run", "one teleoperated run with (or without) the learned fixture", runOptions, runRun);
  addCommand<EvalArgs>(fx, "eval", "the three experiments with and without the fixture over seeds", evalOptions,
                       runEval);
}

CommandRegistrar reg(addFixture);

}  // namespace
}  // namespace apprentice::cli
