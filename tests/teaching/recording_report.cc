// How well the robot observes demonstrations: N demonstrations by different simulated people
// (person seed = first seed + i), each from a configuration of the imitation experiment to
// another (the pair drawn from the seed; the tape first, the others in the order the seed
// gives where the targets allow), recorded with ground truth refused. For every scripted move:
// whether the robot observed the same object in the same place in the sequence, its position
// and heading error against the script, and whether the recognized grasp is the one the
// person took (their own account). Prints a summary; --json the same as JSON. --keep writes
// each recording folder and, beside its files, person.json: the person's own account (times).
//
//   recording_report [--demonstrations N] [--first-seed S | --seeds A,B,..] [--white-glove-noise M] [--keep DIR] [--json]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "common/error.h"
#include "host/cli/synthetic_sources.h"
#include "host/robot/vision_setup.h"
#include "host/task/geometry.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/vision_run.h"
#include "host/teaching/demonstration_recording.h"
#include "host/teaching/teaching_experiment.h"

using namespace apprentice;

namespace {
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double k = p * double(v.size() - 1);
  const size_t lo = size_t(std::floor(k)), hi = size_t(std::ceil(k));
  return v[lo] + (v[hi] - v[lo]) * (k - double(lo));
}
}  // namespace

int main(int argc, char** argv) {
  int n = 10;
  uint64_t first = 101;
  double white = -1;
  bool json = false;
  std::vector<uint64_t> seeds;
  std::string keep;  // write each recording to KEEP/person<seed>
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if (a == "--demonstrations") n = std::stoi(next());
    else if (a == "--first-seed") first = std::stoull(next());
    else if (a == "--white-glove-noise") white = std::stod(next());
    else if (a == "--seeds") {
      std::string list = next();
      for (size_t p = 0; p < list.size();) {
        const size_t q = list.find(',', p);
        seeds.push_back(std::stoull(list.substr(p, q - p)));
        p = q == std::string::npos ? list.size() : q + 1;
      }
    }
    else if (a == "--json") json = true;
    else if (a == "--keep") keep = next();
    else {
      std::fprintf(stderr, "usage: recording_report [--demonstrations N] [--first-seed S] [--white-glove-noise M] [--json]\n");
      return 2;
    }
  }
  if (seeds.empty())
    for (int i = 0; i < n; ++i) seeds.push_back(first + uint64_t(i));
  n = int(seeds.size());
  first = seeds.front();
  try {
    task_robot::SimulatedRobot robot(task_robot::simulatorOptions(task_robot::Perception::kVision, 0.0));
    const sim::Scene first_scene = teaching::teachingScene(0);
    robot.sim.loadScene(first_scene);
    const robot::VisionSetup setup = robot::setUpVision(robot.sim, first_scene);
    const auto recognizer = cli::teachingGraspRecognizer("");
    int moves = 0, observed = 0, grasps_right = 0, handlings_right = 0, warnings = 0;
    std::vector<double> pos_mm, yaw_deg;
    for (int i = 0; i < n; ++i) {
      const uint64_t seed = seeds[size_t(i)];
      std::mt19937_64 rng(seed);
      int s = 0, t = 0;
      std::vector<sim::DemonstrationMove> script;
      for (;;) {
        s = int(rng() % 6);
        t = int(rng() % 6);
        if (s == t) continue;
        try {
          script = teaching::teachingMoves(s, t, "tape", int(rng() % 2));
          break;
        } catch (const Error&) {
        }
      }
      robot.sim.loadScene(teaching::teachingScene(s));
      teaching::RecordOptions ro;
      ro.seed = seed;
      if (white >= 0) ro.white_glove_noise_m = white;
      const teaching::RecordedDemonstration rec = teaching::recordDemonstration(
          robot.link, robot.sim, setup.calibration, setup.models, *recognizer, script, ro);
      if (!keep.empty()) teaching::writeRecording(keep + "/person" + std::to_string(seed), rec);
      sim::SimRequest status;
      status.set_get_demonstration(true);
      const sim::SimResponse account = robot.sim.request(status);
      if (!keep.empty()) {  // the person's own account beside the recording, for analysis
        std::string js;
        google::protobuf::util::JsonPrintOptions jo;
        jo.add_whitespace = true;
        (void)google::protobuf::util::MessageToJsonString(account.demonstration(), &js, jo);
        std::FILE* f = std::fopen((keep + "/person" + std::to_string(seed) + "/person.json").c_str(), "w");
        if (f) {
          std::fputs(js.c_str(), f);
          std::fclose(f);
        }
      }
      const task::Demonstration obs = teaching::observations(rec);
      handlings_right += rec.handlings.size() == script.size();
      warnings += int(rec.warnings.size());
      int right = 0;
      for (size_t k = 0; k < script.size(); ++k) {
        ++moves;
        const int kk = int(k);
        if (kk < obs.moves_size() && obs.moves(kk).object() == script[k].object() && obs.moves_size() == int(script.size())) {
          ++observed;
          pos_mm.push_back(1000 * std::hypot(obs.moves(kk).x() - script[k].x(), obs.moves(kk).y() - script[k].y()));
          yaw_deg.push_back(std::abs(task::wrapAngle_deg(obs.moves(kk).theta_deg() - script[k].theta_deg())));
        }
        if (kk < obs.moves_size() && kk < account.demonstration().completed_size() &&
            obs.moves(kk).grasp() == account.demonstration().completed(kk).grasp())
          ++right;
      }
      grasps_right += right;
      std::fprintf(stderr, "person %llu: configuration %d -> %d, %zu of %zu handlings, %d moves observed, %d grasps right%s\n",
                   (unsigned long long)seed, s + 1, t + 1, rec.handlings.size(), script.size(), obs.moves_size(), right,
                   rec.warnings.empty() ? "" : (", warning: " + rec.warnings.front()).c_str());
    }
    const double p50 = percentile(pos_mm, 0.5), p95 = percentile(pos_mm, 0.95), mx = percentile(pos_mm, 1.0);
    const double y50 = percentile(yaw_deg, 0.5), y95 = percentile(yaw_deg, 0.95), ymx = percentile(yaw_deg, 1.0);
    if (json)
      std::printf("{\"demonstrations\": %d, \"first_seed\": %llu, \"glove\": \"%s\", \"moves\": %d, \"observed\": %d, "
                  "\"handlings_right\": %d, \"grasps_right\": %d, \"warnings\": %d, \"position_mm\": [%.2f, %.2f, %.2f], "
                  "\"yaw_deg\": [%.2f, %.2f, %.2f]}\n",
                  n, (unsigned long long)first, white >= 0 ? ("white " + std::to_string(white)).c_str() : "tracker", moves,
                  observed, handlings_right, grasps_right, warnings, p50, p95, mx, y50, y95, ymx);
    else
      std::printf("%d demonstrations (persons %llu..%llu, %s glove): %d of %d moves observed as scripted, handlings "
                  "right in %d of %d; position median %.2f mm, p95 %.2f, largest %.2f; heading %.2f / %.2f / %.2f deg; "
                  "grasp recognized as the person took it: %d of %d; %d warnings\n",
                  n, (unsigned long long)first, (unsigned long long)seeds.back(),
                  white >= 0 ? ("white " + std::to_string(white) + " m").c_str() : "tracker", observed, moves,
                  handlings_right, n, p50, p95, mx, y50, y95, ymx, grasps_right, moves, warnings);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "recording_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
