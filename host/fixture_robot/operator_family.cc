#include "host/fixture_robot/operator_family.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "host/common/report_values.h"

namespace apprentice::fixture_robot {

namespace {

sim::OperatorOptions options(std::initializer_list<std::pair<const char*, double>> fields) {
  sim::OperatorOptions o;
  const auto* d = o.GetDescriptor();
  const auto* r = o.GetReflection();
  for (const auto& [name, value] : fields) r->SetDouble(&o, d->FindFieldByName(name), value);
  return o;
}

/// Sums over runs with or without the fixture.
struct Side {
  double rms = 0, duration = 0;
  int runs = 0;
};

}  // namespace

std::vector<OperatorMember> operatorFamily() {
  // Written down before the first measurement (docs/operator.md): the crossover adaptation on
  // and off, Levison's remnant, glove white noise 1 mm to 2 cm, reaction delays 0.15 and
  // 0.3 s, and two combinations.
  return {
      {"crossover", options({})},
      {"no_adaptation", options({{"adaptation_time_s", 0.0}})},
      {"remnant", options({{"remnant_ratio", 0.25}})},
      {"glove_5mm", options({{"glove_noise_m", 0.005}})},
      {"glove_1cm", options({{"glove_noise_m", 0.01}})},
      {"glove_2cm", options({{"glove_noise_m", 0.02}})},
      {"glove_2cm_no_adaptation", options({{"glove_noise_m", 0.02}, {"adaptation_time_s", 0.0}})},
      {"delay_0.15s", options({{"reaction_delay_s", 0.15}})},
      {"delay_0.3s", options({{"reaction_delay_s", 0.3}})},
      {"delay_0.3s_remnant_no_adaptation",
       options({{"reaction_delay_s", 0.3}, {"remnant_ratio", 0.25}, {"adaptation_time_s", 0.0}})},
  };
}

std::vector<fixture::Scenario> familyPaths() {
  fixture::Scenario a;
  a.name = "family_a";
  a.waypoints_m = {{0.60, -0.15, 0.12}, {0.38, -0.15, 0.12}, {0.38, -0.15, 0.32}, {0.38, 0.15, 0.32}, {0.38, 0.15, 0.12}};
  fixture::Scenario b;
  b.name = "family_b";
  b.waypoints_m = {{0.40, -0.20, 0.15}, {0.56, -0.04, 0.15}, {0.56, -0.04, 0.30}, {0.56, -0.26, 0.30}, {0.40, -0.26, 0.30}};
  return {a, b};
}

fixture::FixtureOperatorRow operatorRow(const std::string& name, const sim::OperatorOptions& opts,
                                        const Evaluation& ev) {
  fixture::FixtureOperatorRow row;
  row.set_name(name);
  *row.mutable_options() = opts;
  // Experiments in seed order of appearance; a detour's runs leave the line on purpose.
  std::vector<std::string> paths;
  for (const auto& s : ev.seeds)
    for (const auto& r : s.runs)
      if (r.error.empty() && !r.figures.has_detour && std::find(paths.begin(), paths.end(), r.experiment) == paths.end())
        paths.push_back(r.experiment);
  Side all[2];
  double states_sum = 0;
  int models = 0, four = 0, raised = 0, failed = 0;
  for (const auto& s : ev.seeds) {
    if (!s.error.empty()) {
      ++failed;
      continue;
    }
    ++models;
    four += s.states == 4 ? 1 : 0;
    states_sum += s.states;
    for (const auto& r : s.runs) failed += r.error.empty() ? 0 : 1;
  }
  for (const auto& p : paths) {
    Side side[2];
    double states = 0;
    int states_n = 0;
    for (const auto& s : ev.seeds) {
      const ExperimentRun* pair[2] = {nullptr, nullptr};
      for (const auto& r : s.runs)
        if (r.experiment == p && r.error.empty()) pair[r.fixture ? 1 : 0] = &r;
      for (int f = 0; f < 2; ++f) {
        if (!pair[f]) continue;
        side[f].rms += pair[f]->figures.rms_deviation_m;
        side[f].duration += pair[f]->figures.duration_s;
        ++side[f].runs;
        all[f].rms += pair[f]->figures.rms_deviation_m;
        all[f].duration += pair[f]->figures.duration_s;
        ++all[f].runs;
      }
      if (pair[0] && pair[1]) {
        raised += pair[1]->figures.rms_deviation_m > pair[0]->figures.rms_deviation_m ? 1 : 0;
        states += s.states;
        ++states_n;
      }
    }
    fixture::FixtureOperatorPath* pj = row.add_paths();
    pj->set_path(p);
    if (side[0].runs > 0 && side[1].runs > 0) {
      const double off = side[0].rms / side[0].runs, on = side[1].rms / side[1].runs;
      report::setFinite(*pj, &fixture::FixtureOperatorPath::mutable_rms_without_m, off);
      report::setFinite(*pj, &fixture::FixtureOperatorPath::mutable_rms_with_m, on);
      report::setFinite(*pj, &fixture::FixtureOperatorPath::mutable_reduction, 1 - on / off);
      report::setFinite(*pj, &fixture::FixtureOperatorPath::mutable_duration_ratio,
                        (side[1].duration / side[1].runs) / (side[0].duration / side[0].runs));
    }
    if (states_n > 0) report::setFinite(*pj, &fixture::FixtureOperatorPath::mutable_states_found, states / states_n);
  }
  if (all[0].runs > 0 && all[1].runs > 0) {
    const double off = all[0].rms / all[0].runs, on = all[1].rms / all[1].runs;
    report::setFinite(row, &fixture::FixtureOperatorRow::mutable_rms_without_m, off);
    report::setFinite(row, &fixture::FixtureOperatorRow::mutable_rms_with_m, on);
    report::setFinite(row, &fixture::FixtureOperatorRow::mutable_reduction, 1 - on / off);
    report::setFinite(row, &fixture::FixtureOperatorRow::mutable_duration_ratio,
                      (all[1].duration / all[1].runs) / (all[0].duration / all[0].runs));
  }
  if (models > 0) report::setFinite(row, &fixture::FixtureOperatorRow::mutable_states_found, states_sum / models);
  row.set_four_state_models(static_cast<uint32_t>(four));
  row.set_models(static_cast<uint32_t>(models));
  row.set_raised(static_cast<uint32_t>(raised));
  row.set_failed_runs(static_cast<uint32_t>(failed));
  return row;
}

fixture::FixtureEvalReport evaluateOperatorFamily(const EvaluationOptions& base) {
  const auto t0 = std::chrono::steady_clock::now();
  fixture::FixtureEvalReport report;
  for (const OperatorMember& m : operatorFamily()) {
    // Each path trains its own models: one evaluation per path, merged into one row.
    Evaluation merged;
    for (const fixture::Scenario& path : familyPaths()) {
      EvaluationOptions o = base;
      o.scenarios = {path};
      o.operator_options = m.options;
      const std::function<void(const std::string&)> say = base.progress;
      if (say) o.progress = [say, name = m.name](const std::string& line) { say(name + ": " + line); };
      Evaluation ev = evaluateFixture(o);
      for (auto& s : ev.seeds) merged.seeds.push_back(std::move(s));
    }
    *report.add_operators() = operatorRow(m.name, m.options, merged);
  }
  report.set_seed_count(static_cast<uint32_t>(base.seeds));
  report.set_demos(static_cast<uint32_t>(base.demos));
  report.set_wall_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return report;
}

}  // namespace apprentice::fixture_robot
