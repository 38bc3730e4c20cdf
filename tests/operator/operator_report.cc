// operator_report: closed-loop figures of the simulated operator on the simulated arm, for
// tuning and docs/operator.md (a measurement tool, not a test).
//
//   operator_report [--seeds N] [--first-seed S] [--demos N] [--speed X] [--delay X]
//                   [--gain X] [--lookahead X] [--drift X] [--drift-time X] [--tremor X]
//                   [--glove-noise X] [--no-obstacle]
//
// Trains one model on --demos narrow-workspace demonstrations (operator seeds 1000 + d), then
// per seed runs the narrow path without and with the fixture, and the obstacle detour with it.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "host/fixture/fixture_training.h"
#include "tests/operator/closed_loop.h"

using namespace apprentice;

namespace {

double arg(int& i, int argc, char** argv) {
  if (i + 1 >= argc) {
    std::fprintf(stderr, "operator_report: %s needs a value\n", argv[i]);
    std::exit(1);
  }
  char* end = nullptr;
  const double v = std::strtod(argv[++i], &end);
  if (*end != '\0') {
    std::fprintf(stderr, "operator_report: %s: not a number: %s\n", argv[i - 1], argv[i]);
    std::exit(1);
  }
  return v;
}

/// Time from the operator turning onto segment `seg` to the first k <= 0.6 (-1 if never).
double kDropTime(const op_test::RunResult& r, int seg) {
  if (static_cast<int>(r.segment_start_s.size()) <= seg) return -1;
  const double t0 = r.segment_start_s[seg];
  for (const auto& s : r.samples)
    if (s.t_s >= t0 && s.k <= 0.6f) return s.t_s - t0;
  return -1;
}

/// Largest k on segment `seg` (between its start and the next one's).
double maxKOn(const op_test::RunResult& r, int seg) {
  if (static_cast<int>(r.segment_start_s.size()) <= seg) return 0;
  const double t0 = r.segment_start_s[seg];
  const double t1 = static_cast<int>(r.segment_start_s.size()) > seg + 1 ? r.segment_start_s[seg + 1] : 1e9;
  double k = 0;
  for (const auto& s : r.samples)
    if (s.t_s >= t0 && s.t_s < t1) k = std::max(k, static_cast<double>(s.k));
  return k;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 3, first = 1, demos = 5;
  bool obstacle = true;
  sim::TeleoperatorOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds") seeds = static_cast<int>(arg(i, argc, argv));
    else if (a == "--first-seed") first = static_cast<int>(arg(i, argc, argv));
    else if (a == "--demos") demos = static_cast<int>(arg(i, argc, argv));
    else if (a == "--speed") o.speed_m_s = arg(i, argc, argv);
    else if (a == "--delay") o.reaction_delay_s = arg(i, argc, argv);
    else if (a == "--gain") o.correction_gain_per_s = arg(i, argc, argv);
    else if (a == "--lookahead") o.lookahead_m = arg(i, argc, argv);
    else if (a == "--drift") o.drift_m_s = arg(i, argc, argv);
    else if (a == "--drift-time") o.drift_time_s = arg(i, argc, argv);
    else if (a == "--tremor") o.tremor_m = arg(i, argc, argv);
    else if (a == "--glove-noise") o.glove_noise_m = arg(i, argc, argv);
    else if (a == "--no-obstacle") obstacle = false;
    else {
      std::fprintf(stderr, "operator_report: unknown argument %s\n", a.c_str());
      return 1;
    }
  }
  if (seeds < 1 || demos < 1 || first < 0) {
    std::fprintf(stderr, "operator_report: --seeds and --demos must be >= 1\n");
    return 1;
  }
  try {
    o.validate();
    const auto narrow = fixture::narrowWorkspaceWaypoints();
    std::vector<fixture::Demonstration> demo;
    for (int d = 0; d < demos; ++d) {
      const auto r = op_test::teleoperatedRun(narrow, narrow, 1000 + d, nullptr, o);
      std::printf("demo %d: done %d rms %.4f m max %.4f m duration %.2f s faults %u\n", d, r.done,
                  r.rms_deviation_m, r.max_deviation_m, r.duration_s, r.faults);
      demo.push_back(op_test::demonstration(r));
    }
    fixture::FixtureTrainingReport rep;
    const fixture::FixtureModel model = fixture::trainFixtureModel(demo, {}, &rep);
    std::printf("model: %d states:", model.states_size());
    for (const auto& s : model.states())
      std::printf(" (%.2f %.2f %.2f)", s.direction(0), s.direction(1), s.direction(2));
    std::printf("\n");
    double sum_free = 0, sum_fix = 0, dur_free = 0, dur_fix = 0;
    int drops = 0, regained = 0, detours = 0;
    for (int s = first; s < first + seeds; ++s) {
      const auto free = op_test::teleoperatedRun(narrow, narrow, s, nullptr, o);
      const auto fix = op_test::teleoperatedRun(narrow, narrow, s, &model, o);
      sum_free += free.rms_deviation_m;
      sum_fix += fix.rms_deviation_m;
      dur_free += free.duration_s;
      dur_fix += fix.duration_s;
      std::printf("seed %d: free rms %.4f dur %.2f done %d | fixture rms %.4f dur %.2f done %d (%.0f%% lower)", s,
                  free.rms_deviation_m, free.duration_s, free.done, fix.rms_deviation_m, fix.duration_s, fix.done,
                  100 * (1 - fix.rms_deviation_m / free.rms_deviation_m));
      if (obstacle) {
        const auto det = op_test::teleoperatedRun(op_test::obstacleDetour(), narrow, s, &model, o);
        const double drop = kDropTime(det, 1);
        const double kback = maxKOn(det, 4);
        drops += drop >= 0 && drop <= 0.5;
        regained += kback >= 0.7;
        detours += det.done && !det.timed_out;
        std::printf(" | obstacle done %d k-drop %.2f s k back %.2f", det.done, drop, kback);
      }
      std::printf("\n");
    }
    std::printf("mean rms free %.4f fixture %.4f: %.1f%% lower; mean duration free %.2f fixture %.2f s\n",
                sum_free / seeds, sum_fix / seeds, 100 * (1 - sum_fix / sum_free), dur_free / seeds,
                dur_fix / seeds);
    if (obstacle)
      std::printf("obstacle: detour done %d/%d, k <= 0.6 within 0.5 s %d/%d, k >= 0.7 again %d/%d\n", detours,
                  seeds, drops, seeds, regained, seeds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "operator_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
