// operator_report: closed-loop figures of the simulated operator on the simulated arm, for
// tuning and docs/operator.md (a measurement tool, not a test).
//
//   operator_report [--seeds N] [--first-seed S] [--demos N] [--speed X] [--delay X]
//                   [--gain X] [--lookahead X] [--drift X] [--drift-time X] [--tremor X]
//                   [--glove-noise X] [--prediction X] [--end-gain X] [--no-obstacle]
//                   [--trace SEED] [--line] [--kinematic] [--exact-directions] [--phases]
//                   [--alpha X] [--filter 0|1] [--accel X] [--hand-noise X] [--adaptation X] [--adaptation-floor X] [--settle X]
//                   [--model-per-seed] [--svm-c X] [--hmm-floor X] [--dead-zone-update]
//
// --line: a straight 0.6 m +y path instead of the narrow workspace (model still trained on
// the narrow path); --kinematic: no arm (kinematicRun in closed_loop.h), for fast sweeps;
// --exact-directions: the trained states' directions snapped to the axes (a diagnosis);
// --push: only the fixture's effect on a steady sideways hand push (no operator);
// --alpha: the firmware's teleop.filter_alpha (hand tracker gain; 1 = raw differences);
// --filter: the firmware's teleop.filter (0 the alpha-beta tracker, 1 the Kalman filter);
// --accel / --hand-noise: the Kalman filter's teleop.hand_accel_m_s2 and teleop.hand_noise_m
// (0: the noise estimated on line);
// --adaptation / --adaptation-floor / --settle: the operator's crossover adaptation (time
// constant, 0 = off; floor; time left out after each turn);
// --model-per-seed: a model per seed from demonstrations seed*1000+1..N (as fixture eval);
// --svm-c / --hmm-floor: the training's SVM C and Baum-Welch probability floor;
// --train-glove-noise: the demonstrations' glove noise when not --glove-noise's;
// --dead-zone-update: the fixture's estimate only at dead-zone steps (fixture.per_sample 0)
// instead of at every glove sample;
// --phases: squared deviation split into corners (1 s after each turn), end (within 4 cm of
// the last waypoint) and straight lines.
//
// Trains one model on --demos narrow-workspace demonstrations (operator seeds 1000 + d), then
// per seed runs the narrow path without and with the fixture, and the obstacle detour with it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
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

/// Mean squared deviation from `path` split into phases: within 1 s after turning onto a
/// segment (corner), within 4 cm of the end (end) and the rest (straight); as RMS over each
/// phase and its share of the total squared deviation.
struct PhaseSums {
  double sum[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
};
PhaseSums g_phase_free, g_phase_fix;

std::string phases(const op_test::RunResult& r, const std::vector<Eigen::Vector3d>& path, PhaseSums& acc) {
  double sum[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
  for (const auto& x : r.samples) {
    int ph = 2;
    if ((x.ee_m - path.back()).norm() < 0.04) ph = 1;
    else
      for (size_t j = 1; j < r.segment_start_s.size(); ++j)
        if (x.t_s >= r.segment_start_s[j] && x.t_s < r.segment_start_s[j] + 1.0) ph = 0;
    const double d = fixture::distanceToPath_m(path, x.ee_m);
    sum[ph] += d * d;
    ++n[ph];
  }
  for (int k = 0; k < 3; ++k) {
    acc.sum[k] += sum[k];
    acc.n[k] += n[k];
  }
  const double total = sum[0] + sum[1] + sum[2];
  char buf[256];
  std::snprintf(buf, sizeof buf, "corner %.4f (%.0f%%) end %.4f (%.0f%%) straight %.4f (%.0f%%)",
                n[0] ? std::sqrt(sum[0] / n[0]) : 0.0, 100 * sum[0] / total, n[1] ? std::sqrt(sum[1] / n[1]) : 0.0,
                100 * sum[1] / total, n[2] ? std::sqrt(sum[2] / n[2]) : 0.0, 100 * sum[2] / total);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 3, first = 1, demos = 5;
  bool obstacle = true;
  int trace = -1;
  bool per_seed = false;
  bool line = false, show_phases = false, kinematic = false, exact = false, push = false;
  sim::TeleoperatorOptions o;
  double train_noise = -1;
  fixture::FixtureTrainingOptions topt;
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
    else if (a == "--train-glove-noise") train_noise = arg(i, argc, argv);
    else if (a == "--no-obstacle") obstacle = false;
    else if (a == "--prediction") o.prediction = arg(i, argc, argv);
    else if (a == "--end-gain") o.end_gain_per_s = arg(i, argc, argv);
    else if (a == "--adaptation") o.adaptation_time_s = arg(i, argc, argv);
    else if (a == "--adaptation-floor") o.adaptation_floor = arg(i, argc, argv);
    else if (a == "--alpha") op_test::filterAlpha() = arg(i, argc, argv);
    else if (a == "--filter") op_test::filterMode() = static_cast<int>(arg(i, argc, argv));
    else if (a == "--accel") op_test::kalmanSettings().accel_m_s2 = arg(i, argc, argv);
    else if (a == "--hand-noise") op_test::kalmanSettings().noise_m = arg(i, argc, argv);
    else if (a == "--settle") o.adaptation_settle_s = arg(i, argc, argv);
    else if (a == "--model-per-seed") per_seed = true;
    else if (a == "--svm-c") topt.svm.c = arg(i, argc, argv);
    else if (a == "--hmm-floor") topt.hmm.probability_floor = arg(i, argc, argv);
    else if (a == "--line") line = true;
    else if (a == "--kinematic") kinematic = true;
    else if (a == "--exact-directions") exact = true;
    else if (a == "--push") push = true;
    else if (a == "--phases") show_phases = true;
    else if (a == "--dead-zone-update") op_test::stateUpdate() = fixture::StateUpdate::kDeadZone;
    else if (a == "--trace") trace = static_cast<int>(arg(i, argc, argv));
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
    auto runner = kinematic ? op_test::kinematicRun : op_test::teleoperatedRun;
    sim::TeleoperatorOptions demo_options = o;
    if (train_noise >= 0) demo_options.glove_noise_m = train_noise;
    std::vector<fixture::Demonstration> demo;
    for (int d = 0; d < demos; ++d) {
      const auto r = runner(narrow, narrow, 1000 + d, nullptr, demo_options);
      std::printf("demo %d: done %d rms %.4f m max %.4f m duration %.2f s faults %u\n", d, r.done,
                  r.rms_deviation_m, r.max_deviation_m, r.duration_s, r.faults);
      demo.push_back(op_test::demonstration(r));
    }
    fixture::FixtureTrainingReport rep;
    fixture::FixtureModel model = fixture::trainFixtureModel(demo, topt, &rep);
    if (exact) {  // diagnosis: the learned states with their directions snapped to the axes
      for (auto& st : *model.mutable_states()) {
        int best = 0;
        for (int k = 1; k < 3; ++k)
          if (std::abs(st.direction(k)) > std::abs(st.direction(best))) best = k;
        for (int k = 0; k < 3; ++k) st.set_direction(k, k == best ? (st.direction(k) > 0 ? 1.0f : -1.0f) : 0.0f);
      }
    }
    std::printf("model: %d states:", model.states_size());
    for (const auto& s : model.states())
      std::printf(" (%.2f %.2f %.2f)", s.direction(0), s.direction(1), s.direction(2));
    std::printf("\nA diagonal:");
    for (int i = 0; i < model.states_size(); ++i)
      std::printf(" %.3f", model.transition(i * model.states_size() + i));
    std::printf("\n");
    if (push) {
      // A steady sideways push through the fixture alone: the hand moves +y at speed_m_s with
      // 2 cm/s along +x, and again along -x (the mean of the two cancels the learned line's
      // tilt), for 3 s sampled at 30 Hz with the glove noise (seeds 1..N).
      for (int s = first; s < first + seeds; ++s) {
        double ratio[2], ksum = 0;
        for (int side = 0; side < 2; ++side) {
          fixture::VirtualFixture vf(model);
          std::mt19937_64 rng(s);
          std::normal_distribution<double> n01;
          Eigen::Vector3d hand(0, 0, 0), ee(0, 0, 0), prev(0, 0, 0);
          const double dt = 1.0 / 30;
          for (int i = 0; i <= 90; ++i) {
            if (i > 0) hand += Eigen::Vector3d(side ? -0.02 : 0.02, o.speed_m_s, 0) * dt;
            Eigen::Vector3d h = hand;
            for (int k = 0; k < 3; ++k) h[k] += o.glove_noise_m * n01(rng);
            if (i > 0) {
              vf.observe({h, i * dt});
              ee += vf.outputVelocity((h - prev) / dt) * dt;
              ksum += vf.estimate().k;
            }
            prev = h;
          }
          ratio[side] = ee.x() / hand.x();
        }
        std::printf("push seed %d: EE/hand sideways +x %.3f, -x %.3f, mean %.3f (mean k %.3f)\n", s, ratio[0],
                    ratio[1], 0.5 * (ratio[0] + ratio[1]), ksum / 180);
      }
      return 0;
    }
    double sum_free = 0, sum_fix = 0, dur_free = 0, dur_fix = 0;
    const std::vector<Eigen::Vector3d> path =
        line ? std::vector<Eigen::Vector3d>{{0.40, -0.30, 0.10}, {0.40, 0.30, 0.10}} : narrow;
    int drops = 0, regained = 0, detours = 0;
    for (int s = first; s < first + seeds; ++s) {
      if (per_seed) {  // like `apprentice fixture eval`: demonstrations seed*1000+1..demos
        std::vector<fixture::Demonstration> own;
        for (int d = 1; d <= demos; ++d) own.push_back(op_test::demonstration(runner(narrow, narrow, s * 1000 + d, nullptr, o)));
        model = fixture::trainFixtureModel(own, topt);
      }
      const auto free = runner(path, path, s, nullptr, o);
      const auto fix = runner(path, path, s, &model, o);
      if (s == trace) {
        for (const auto* r : {&free, &fix}) {
          std::printf("trace seed %d %s; segment starts:", s, r == &free ? "free" : "fixture");
          for (double t : r->segment_start_s) std::printf(" %.2f", t);
          std::printf("\n");
          for (size_t i = 0; i < r->samples.size(); i += (getenv("TRACE_ALL") ? 1 : 5)) {
            const auto& x = r->samples[i];
            std::printf("  t %.2f ee %.3f %.3f %.3f dev %.4f k %.2f state %d hand %.3f %.3f %.3f seen %.3f %.3f %.3f v %.3f %.3f %.3f r %.2f\n", x.t_s, x.ee_m.x(), x.ee_m.y(),
                        x.ee_m.z(), fixture::distanceToPath_m(path, x.ee_m), x.k, x.state, x.hand_m.x(), x.hand_m.y(), x.hand_m.z(), x.seen_m.x(), x.seen_m.y(), x.seen_m.z(), x.v_cmd.x(), x.v_cmd.y(), x.v_cmd.z(), x.responsiveness);
          }
        }
      }
      if (show_phases)
        std::printf("  phases free: %s\n  phases fixture: %s\n", phases(free, path, g_phase_free).c_str(),
                    phases(fix, path, g_phase_fix).c_str());
      sum_free += free.rms_deviation_m;
      sum_fix += fix.rms_deviation_m;
      dur_free += free.duration_s;
      dur_fix += fix.duration_s;
      std::printf("seed %d: free rms %.4f dur %.2f done %d | fixture rms %.4f dur %.2f done %d (%.0f%% lower)", s,
                  free.rms_deviation_m, free.duration_s, free.done, fix.rms_deviation_m, fix.duration_s, fix.done,
                  100 * (1 - fix.rms_deviation_m / free.rms_deviation_m));
      if (obstacle) {
        const auto det = runner(op_test::obstacleDetour(), narrow, s, &model, o);
        const double drop = op_test::kDropTime(det, 1);
        const double kback = op_test::maxKOn(det, 4);
        if (s == trace) {
          std::printf("trace seed %d obstacle; segment starts:", s);
          for (double t : det.segment_start_s) std::printf(" %.2f", t);
          std::printf("\n");
          for (const auto& x : det.samples)
            if (x.t_s >= det.segment_start_s[1] - 0.3 && x.t_s <= det.segment_start_s[1] + 1.2)
              std::printf("  t %.2f ee %.3f %.3f %.3f k %.2f state %d hand %.3f %.3f %.3f\n", x.t_s, x.ee_m.x(), x.ee_m.y(),
                          x.ee_m.z(), x.k, x.state, x.hand_m.x(), x.hand_m.y(), x.hand_m.z());
        }
        drops += drop >= 0 && drop <= 0.5;
        regained += kback >= 0.7;
        detours += det.done && !det.timed_out;
        std::printf(" | obstacle done %d k-drop %.2f s release %.2f s k back %.2f", det.done, drop,
                    op_test::releaseTime(det, 1), kback);
      }
      std::printf("\n");
    }
    std::printf("mean rms free %.4f fixture %.4f: %.1f%% lower; mean duration free %.2f fixture %.2f s\n",
                sum_free / seeds, sum_fix / seeds, 100 * (1 - sum_fix / sum_free), dur_free / seeds,
                dur_fix / seeds);
    if (show_phases)
      for (const PhaseSums* p : {&g_phase_free, &g_phase_fix})
        std::printf("all seeds %s: RMS corner %.4f end %.4f straight %.4f m\n", p == &g_phase_free ? "free" : "fixture",
                    std::sqrt(p->sum[0] / std::max(1, p->n[0])), std::sqrt(p->sum[1] / std::max(1, p->n[1])),
                    std::sqrt(p->sum[2] / std::max(1, p->n[2])));
    if (obstacle)
      std::printf("obstacle: detour done %d/%d, k <= 0.6 within 0.5 s %d/%d, k >= 0.7 again %d/%d\n", detours,
                  seeds, drops, seeds, regained, seeds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "operator_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
