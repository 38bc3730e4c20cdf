// home_slam_eval: maps the simulated home by following the person once round a route (SLAM),
// then localizes against that map while following the person round the route again and again
// for a given time, and prints the position and heading errors against the simulator's truth.
//   home_slam_eval [--home examples/home/default_home.json] [--route patrol] [--minutes 10]
//                  [--seed 1] [--json]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common/error.h"
#include "tests/mapping/tour_run.h"

namespace {
struct Stats {
  double mean = 0, rms = 0, p95 = 0, max = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x, s.rms += x * x, s.max = std::max(s.max, x);
  s.mean /= v.size();
  s.rms = std::sqrt(s.rms / v.size());
  std::sort(v.begin(), v.end());
  s.p95 = v[static_cast<size_t>(0.95 * (v.size() - 1))];
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  std::string home = std::string(APPRENTICE_SOURCE_DIR) + "/examples/home/default_home.json";
  std::string route = "patrol";
  double minutes = 10;
  uint64_t seed = 1;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "home_slam_eval: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--home") home = next();
    else if (a == "--route") route = next();
    else if (a == "--minutes") minutes = std::stod(next());
    else if (a == "--seed") seed = std::stoull(next());
    else if (a == "--json") json = true;
    else {
      std::fprintf(stderr, "home_slam_eval: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  try {
    using namespace apprentice;
    const auto plan = sim::home::loadHome(home);
    tour::TourConfig cfg;
    cfg.route = route;
    cfg.seed = seed;
    const auto mapped = tour::runTour(plan, cfg);
    if (!mapped.finished) throw Error("the mapping tour did not finish (base stuck?)");
    tour::TourConfig loc = cfg;
    loc.seed = seed + 1000;
    loc.duration_s = minutes * 60;
    const auto run = tour::runTour(plan, loc, &*mapped.grid);
    std::vector<double> ep, eh, sp, sh;
    for (size_t i = 0; i < run.truth.size(); ++i)
      ep.push_back(run.positionError_m(i)), eh.push_back(run.headingError_rad(i) * 180 / M_PI);
    for (size_t i = 0; i < mapped.truth.size(); ++i)
      sp.push_back(mapped.positionError_m(i)), sh.push_back(mapped.headingError_rad(i) * 180 / M_PI);
    const Stats lp = stats(ep), lh = stats(eh), mpos = stats(sp), mh = stats(sh);
    if (json) {
      std::printf(
          "{\"home\": \"%s\", \"route\": \"%s\", \"seed\": %llu, \"mapping\": {\"time_s\": %.1f, "
          "\"scans\": %zu, \"position_error_m\": {\"mean\": %.4f, \"rms\": %.4f, \"p95\": %.4f, "
          "\"max\": %.4f}, \"heading_error_deg\": {\"mean\": %.3f, \"max\": %.3f}, \"bumps\": %d}, "
          "\"localization\": {\"time_s\": %.1f, \"scans\": %zu, \"laps\": %d, \"walked_m\": %.1f, "
          "\"position_error_m\": {\"mean\": %.4f, \"rms\": %.4f, \"p95\": %.4f, \"max\": %.4f}, "
          "\"heading_error_deg\": {\"mean\": %.3f, \"p95\": %.3f, \"max\": %.3f}, "
          "\"rejected_matches\": %d, \"bumps\": %d}}\n",
          plan.id().c_str(), route.c_str(), static_cast<unsigned long long>(seed), mapped.time_s,
          mapped.truth.size(), mpos.mean, mpos.rms, mpos.p95, mpos.max, mh.mean, mh.max,
          mapped.bumps, run.time_s, run.truth.size(), run.laps, run.walked_m, lp.mean, lp.rms,
          lp.p95, lp.max, lh.mean, lh.p95, lh.max, run.rejected_matches, run.bumps);
    } else {
      std::printf("home %s, route '%s', seed %llu\n", plan.id().c_str(), route.c_str(),
                  static_cast<unsigned long long>(seed));
      std::printf("%-14s %8s %7s %9s %9s %9s %9s %9s %9s %6s\n", "run", "time_s", "scans",
                  "mean_m", "rms_m", "p95_m", "max_m", "mean_deg", "max_deg", "bumps");
      std::printf("%-14s %8.1f %7zu %9.4f %9.4f %9.4f %9.4f %9.3f %9.3f %6d\n", "mapping (SLAM)",
                  mapped.time_s, mapped.truth.size(), mpos.mean, mpos.rms, mpos.p95, mpos.max,
                  mh.mean, mh.max, mapped.bumps);
      std::printf("%-14s %8.1f %7zu %9.4f %9.4f %9.4f %9.4f %9.3f %9.3f %6d\n", "localization",
                  run.time_s, run.truth.size(), lp.mean, lp.rms, lp.p95, lp.max, lh.mean, lh.max,
                  run.bumps);
      std::printf("localization: %d laps, the person walked %.1f m, %d matches distrusted\n",
                  run.laps, run.walked_m, run.rejected_matches);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "home_slam_eval: %s\n", e.what());
    return 1;
  }
}
