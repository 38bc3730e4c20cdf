#include "host/fixture_robot/fixture_evaluation.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "host/common/report_values.h"
#include "host/fixture/fixture_training.h"

namespace apprentice::fixture_robot {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

SeedResult runSeed(SimRobot& robot, int seed, const EvaluationOptions& o, const fixture::Scenario& training,
                   const std::vector<fixture::Scenario>& scenarios, const std::function<void(const std::string&)>& say) {
  SeedResult r;
  r.seed = seed;
  FixtureModel model;
  try {
    std::vector<Demonstration> demos;
    for (int d = 1; d <= o.demos; ++d) {
      TeleopRunOptions t;
      t.scenario = training;
      t.seed = static_cast<uint64_t>(seed) * 1000 + d;
      t.operator_options = o.operator_options;
      t.telemetry_hz = o.telemetry_hz;
      t.speedup = robot.speedup();
      demos.push_back(runDemonstration(runTeleoperation(robot.link(), robot.sim(), t)));
    }
    fixture::FixtureTrainingOptions to;
    to.seed = static_cast<uint64_t>(seed);
    model = fixture::trainFixtureModel(demos, to);
    r.states = model.states_size();
    r.directions = stateDirections(model);
    say("seed " + std::to_string(seed) + ": trained on " + std::to_string(o.demos) + " demonstrations, " +
        std::to_string(r.states) + " states");
  } catch (const std::exception& e) {
    r.error = e.what();
    say("seed " + std::to_string(seed) + ": training failed: " + r.error);
    return r;
  }
  for (size_t e = 0; e < scenarios.size(); ++e) {
    for (bool fix : {false, true}) {
      ExperimentRun x;
      x.seed = seed;
      x.experiment = scenarios[e].name;
      x.fixture = fix;
      x.operator_seed = static_cast<uint64_t>(seed) * 1000 + 500 + e;
      try {
        TeleopRunOptions t;
        t.scenario = scenarios[e];
        t.seed = x.operator_seed;
        t.model = fix ? &model : nullptr;
        t.use_fixture = fix;
        t.operator_options = o.operator_options;
        t.telemetry_hz = o.telemetry_hz;
        t.speedup = robot.speedup();
        const FixtureRun run = runTeleoperation(robot.link(), robot.sim(), t);
        x.figures = computeRunFigures(run, &r.directions);
        std::string line = "seed " + std::to_string(seed) + " " + x.experiment + (fix ? " fixture" : " no fixture") +
                           ": rms " + fmt("%.1f mm", x.figures.rms_deviation_m * 1000) + ", " +
                           fmt("%.1f s", x.figures.duration_s);
        if (x.figures.has_detour && fix)
          line += ", k drop " + (std::isfinite(x.figures.k_drop_s) ? fmt("%.2f s", x.figures.k_drop_s) : "never") +
                  ", detour " + (x.figures.detour_completed ? "done" : "NOT done") + ", " +
                  (x.figures.regained ? "regained" : "NOT regained");
        say(line);
      } catch (const std::exception& ex) {
        x.error = ex.what();
        say("seed " + std::to_string(seed) + " " + x.experiment + (fix ? " fixture" : " no fixture") +
            ": FAILED: " + x.error);
      }
      r.runs.push_back(x);
    }
  }
  return r;
}

}  // namespace

std::vector<EvaluationRow> summarizeEvaluation(const std::vector<SeedResult>& seeds,
                                               const std::vector<std::string>& experiments) {
  std::vector<EvaluationRow> rows;
  for (const auto& ex : experiments) {
    for (bool fix : {false, true}) {
      EvaluationRow row;
      row.experiment = ex;
      row.fixture = fix;
      double rms = 0, rmsf = 0, dur = 0, states = 0, done = 0, right = 0;
      int right_n = 0, detour_n = 0, drop_n = 0, within = 0, detour_done = 0, regained = 0, released = 0;
      double drop_sum = 0, drop_max = 0;
      for (const auto& s : seeds) {
        for (const auto& r : s.runs) {
          if (r.experiment != ex || r.fixture != fix) continue;
          if (!r.error.empty()) {
            ++row.failed;
            continue;
          }
          const auto& f = r.figures;
          ++row.runs;
          rms += f.rms_deviation_m;
          rmsf += f.rms_from_followed_m;
          dur += f.duration_s;
          states += s.states;
          done += f.completed ? 1 : 0;
          if (!f.has_detour && !f.state_agreement.empty() && fix) {
            ++right_n;
            right += f.right_states ? 1 : 0;
          }
          if (f.has_detour) {
            ++detour_n;
            detour_done += f.detour_completed ? 1 : 0;
            if (fix) {
              regained += f.regained ? 1 : 0;
              released += std::isfinite(f.release_s) && f.release_s <= 0.5 ? 1 : 0;
              if (std::isfinite(f.k_drop_s)) {
                ++drop_n;
                drop_sum += f.k_drop_s;
                drop_max = std::max(drop_max, f.k_drop_s);
                within += f.k_drop_s <= 0.5 ? 1 : 0;
              }
            }
          }
        }
      }
      if (row.runs > 0) {
        row.mean_rms_m = rms / row.runs;
        row.mean_rms_followed_m = rmsf / row.runs;
        row.mean_duration_s = dur / row.runs;
        row.mean_states = states / row.runs;
        row.completed = done / row.runs;
      }
      if (right_n > 0) row.right_states = right / right_n;
      if (detour_n > 0) {
        row.detour_done = static_cast<double>(detour_done) / detour_n;
        if (fix) {
          row.regained = static_cast<double>(regained) / detour_n;
          row.k_drop_within = static_cast<double>(within) / detour_n;
          row.released_within = static_cast<double>(released) / detour_n;
          if (drop_n > 0) {
            row.mean_k_drop_s = drop_sum / drop_n;
            row.max_k_drop_s = drop_max;
          }
        }
      }
      rows.push_back(row);
    }
  }
  return rows;
}

Evaluation evaluateFixture(const EvaluationOptions& o) {
  if (o.seeds < 1 || o.seeds > 1000) throw Error("--seeds must be in [1, 1000]");
  if (o.first_seed < 1 || o.first_seed > 1000000) throw Error("--first-seed must be in [1, 1000000]");
  const fixture::Scenario training = o.scenarios.empty() ? fixture::resolveScenario(o.training) : o.scenarios.front();
  if (o.demos < 1 || o.demos > 50) throw Error("--demos must be in [1, 50]");
  if (o.workers < 1 || o.workers > 8) throw Error("--workers must be in [1, 8]");
  validateSimRobotOptions(o.robot);
  if (o.experiments.empty() && o.scenarios.empty()) throw Error("--experiments: give at least one scenario");
  std::vector<fixture::Scenario> scenarios;
  std::vector<std::string> names;
  const size_t count = o.scenarios.empty() ? o.experiments.size() : o.scenarios.size();
  for (size_t i = 0; i < count; ++i) {
    if (o.scenarios.empty()) {
      scenarios.push_back(fixture::resolveScenario(o.experiments[i]));
    } else {
      fixture::validateScenario(o.scenarios[i], "scenario " + o.scenarios[i].name);
      scenarios.push_back(o.scenarios[i]);
    }
    for (const auto& n : names)
      if (n == scenarios.back().name) throw Error("--experiments: scenario '" + n + "' given twice");
    names.push_back(scenarios.back().name);
  }
  const int workers = o.robot.link_url.empty() ? std::min(o.workers, o.seeds) : 1;
  const auto t0 = std::chrono::steady_clock::now();
  std::mutex mu;
  auto say = [&](const std::string& line) {
    if (!o.progress) return;
    std::lock_guard<std::mutex> g(mu);
    o.progress(line);
  };
  std::vector<SeedResult> results(o.seeds);
  std::atomic<int> next{1};
  std::vector<std::string> worker_errors(workers);
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) {
    threads.emplace_back([&, w] {
      try {
        SimRobot robot(o.robot);
        for (int s; (s = next.fetch_add(1)) <= o.seeds;)
          results[s - 1] = runSeed(robot, o.first_seed + s - 1, o, training, scenarios, say);
      } catch (const std::exception& e) {
        worker_errors[w] = e.what();
      }
    });
  }
  for (auto& t : threads) t.join();
  Evaluation ev;
  for (auto& r : results) {
    if (r.seed == 0) continue;  // never run: its worker failed
    if (r.error.empty() && r.states == 4) ++ev.four_state_models;
    ev.seeds.push_back(std::move(r));
  }
  if (static_cast<int>(ev.seeds.size()) < o.seeds) {
    std::string why;
    for (const auto& e : worker_errors)
      if (!e.empty()) why = e;
    throw Error("evaluation stopped after " + std::to_string(ev.seeds.size()) + " of " + std::to_string(o.seeds) +
                " seeds: " + (why.empty() ? "a simulator failed" : why));
  }
  ev.rows = summarizeEvaluation(ev.seeds, names);
  ev.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return ev;
}

namespace {

FixtureEvalRow rowReport(const EvaluationRow& r) {
  FixtureEvalRow j;
  j.set_experiment(r.experiment);
  j.set_fixture(r.fixture);
  j.set_runs(static_cast<uint32_t>(r.runs));
  j.set_failed(static_cast<uint32_t>(r.failed));
  const std::pair<google::protobuf::DoubleValue* (FixtureEvalRow::*)(), double> means[] = {
      {&FixtureEvalRow::mutable_mean_rms_deviation_m, r.mean_rms_m},
      {&FixtureEvalRow::mutable_mean_rms_from_followed_m, r.mean_rms_followed_m},
      {&FixtureEvalRow::mutable_mean_duration_s, r.mean_duration_s},
      {&FixtureEvalRow::mutable_mean_states, r.mean_states},
      {&FixtureEvalRow::mutable_completed, r.completed},
      {&FixtureEvalRow::mutable_right_states, r.right_states},
      {&FixtureEvalRow::mutable_mean_k_drop_s, r.mean_k_drop_s},
      {&FixtureEvalRow::mutable_max_k_drop_s, r.max_k_drop_s},
      {&FixtureEvalRow::mutable_k_drop_within_0_5_s, r.k_drop_within},
      {&FixtureEvalRow::mutable_released_within_0_5_s, r.released_within},
      {&FixtureEvalRow::mutable_detour_completed, r.detour_done},
      {&FixtureEvalRow::mutable_regained, r.regained}};
  for (const auto& [field, v] : means) report::setFinite(j, field, v);
  return j;
}

}  // namespace

FixtureEvalReport evaluationReport(const Evaluation& ev, const EvaluationOptions& o) {
  FixtureEvalReport r;
  for (const auto& row : ev.rows) *r.add_rows() = rowReport(row);
  // The comparison the thesis left open: RMS and duration with against without the fixture.
  for (size_t i = 0; i + 1 < ev.rows.size(); i += 2) {
    const auto& off = ev.rows[i];
    const auto& on = ev.rows[i + 1];
    FixtureComparison* c = r.add_comparison();
    c->set_experiment(off.experiment);
    report::setFinite(*c, &FixtureComparison::mutable_rms_reduction, 1 - on.mean_rms_m / off.mean_rms_m);
    report::setFinite(*c, &FixtureComparison::mutable_duration_ratio, on.mean_duration_s / off.mean_duration_s);
  }
  for (const auto& s : ev.seeds) {
    FixtureEvalSeed* sj = r.add_seeds();
    sj->set_seed(static_cast<uint32_t>(s.seed));
    sj->set_states(static_cast<uint32_t>(s.states));
    if (!s.error.empty()) sj->mutable_error()->set_value(s.error);
    for (const auto& run : s.runs) {
      FixtureEvalRun* rj = sj->add_runs();
      if (run.error.empty()) *rj->mutable_figures() = figuresReport(run.figures, run.fixture);
      else rj->mutable_error()->set_value(run.error);
      rj->set_experiment(run.experiment);
      rj->set_fixture(run.fixture);
      rj->set_operator_seed(static_cast<uint32_t>(run.operator_seed));
    }
  }
  r.set_seed_count(static_cast<uint32_t>(o.seeds));
  r.set_demos(static_cast<uint32_t>(o.demos));
  r.set_four_state_models(static_cast<uint32_t>(ev.four_state_models));
  r.set_wall_time_s(ev.wall_s);
  return r;
}

FixtureEvalReport runFixtureEvaluation(const EvaluationOptions& options) {
  return evaluationReport(evaluateFixture(options), options);
}

}  // namespace apprentice::fixture_robot
