// home_slam_eval: maps the simulated home by following the person once round a route (SLAM),
// then localizes against that map while following the person round the route again and again
// for a given time, and prints the position and heading errors against the simulator's truth.
//   home_slam_eval [--home examples/home/default_home.json] [--route patrol] [--minutes 10]
//                  [--seed 1] [--json] [--map-out home.pb] [--plot map.png]
// --map-out writes the map file of the mapping tour (navigation graph from the estimated
// trajectory with the person's door marks and room names, and the grid); --plot draws the grid,
// the graph (door nodes red) and the mapping tour's true (green) and estimated (blue) paths.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "host/cli/home_tour.h"
#include "host/mapping/map_file.h"
#include "host/mapping/map_plot.h"

namespace {

// The map drawn as `apprentice map show --plot` draws it, with the mapping tour's true (green)
// and estimated (blue) paths on top.
void plot(const std::string& path, const apprentice::mapping::HomeMap& map, const apprentice::tour::TourOutcome& tour) {
  auto canvas = apprentice::mapping::drawMap(map);
  for (size_t i = 1; i < tour.truth.size(); ++i) {
    cv::line(canvas.image, canvas.pixel(tour.truth[i - 1].position_m()), canvas.pixel(tour.truth[i].position_m()),
             cv::Scalar(0, 170, 0), 1);
    cv::line(canvas.image, canvas.pixel(tour.estimate[i - 1].position_m()),
             canvas.pixel(tour.estimate[i].position_m()), cv::Scalar(220, 80, 0), 1);
  }
  if (!cv::imwrite(path, canvas.image)) throw apprentice::Error("cannot write the plot " + path);
}

}  // namespace

int main(int argc, char** argv) {
  std::string home = std::string(APPRENTICE_SOURCE_DIR) + "/examples/home/default_home.json";
  std::string route = "patrol";
  double minutes = 10;
  uint64_t seed = 1;
  bool json = false;
  std::string map_out, plot_out;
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
    else if (a == "--map-out") map_out = next();
    else if (a == "--plot") plot_out = next();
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
    const mapping::HomeMap map = tour::mapOfTour(plan, mapped);
    const auto& graph = map.graph;
    if (!map_out.empty()) mapping::saveMap(map_out, map);
    if (!plot_out.empty()) plot(plot_out, map, mapped);
    // Scoring the rooms against the truth.
    const tour::RoomScore score = tour::scoreRooms(plan, graph);
    const int right = score.in_labelled_room, room_nodes = score.room_nodes,
              right_away = score.away_and_in_labelled_room;
    std::string mismatches;
    for (const auto& m : score.misplaced) mismatches += "graph: " + m + "\n";
    tour::TourConfig loc = cfg;
    loc.seed = seed + 1000;
    loc.duration_s = minutes * 60;
    const auto run = tour::runTour(plan, loc, &*mapped.grid);
    std::vector<double> ep, eh, sp, sh;
    for (size_t i = 0; i < run.truth.size(); ++i)
      ep.push_back(run.positionError_m(i)), eh.push_back(run.headingError_rad(i) * 180 / M_PI);
    for (size_t i = 0; i < mapped.truth.size(); ++i)
      sp.push_back(mapped.positionError_m(i)), sh.push_back(mapped.headingError_rad(i) * 180 / M_PI);
    const tour::ErrorStats lp = tour::errorStats(ep), lh = tour::errorStats(eh), mpos = tour::errorStats(sp),
                           mh = tour::errorStats(sh);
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
      if (!mapped.refined.empty()) {
        std::vector<double> rp, rh;
        for (size_t i = 0; i < mapped.refined.size(); ++i) {
          rp.push_back(std::hypot(mapped.refined[i].x_m - mapped.truth[i].x_m, mapped.refined[i].y_m - mapped.truth[i].y_m));
          rh.push_back(std::abs(mapping::wrapToPi_rad(mapped.refined[i].theta_rad - mapped.truth[i].theta_rad)) * 180 / M_PI);
        }
        const tour::ErrorStats a = tour::errorStats(rp), b = tour::errorStats(rh);
        std::printf("%-14s %8.1f %7zu %9.4f %9.4f %9.4f %9.4f %9.3f %9.3f %6s\n", "map refined", mapped.time_s,
                    mapped.refined.size(), a.mean, a.rms, a.p95, a.max, b.mean, b.max, "");
      }
      std::printf("%-14s %8.1f %7zu %9.4f %9.4f %9.4f %9.4f %9.3f %9.3f %6d\n", "localization",
                  run.time_s, run.truth.size(), lp.mean, lp.rms, lp.p95, lp.max, lh.mean, lh.max,
                  run.bumps);
      std::printf("localization: %d laps, the person walked %.1f m, %d matches distrusted\n",
                  run.laps, run.walked_m, run.rejected_matches);
      size_t worst = 0;
      for (size_t i = 0; i < run.truth.size(); ++i)
        if (run.positionError_m(i) > run.positionError_m(worst)) worst = i;
      if (!run.truth.empty()) {
        const auto& st = plan.description().robot_start();
        const Eigen::Vector2d w = tour::toHome({st.x_m(), st.y_m(), st.theta_rad()}, run.truth[worst]);
        std::printf("localization: the largest error, %.3f m, at %.1f s, the robot at (%.2f, %.2f) in '%s'\n",
                    run.positionError_m(worst), worst * cfg.dt_s * cfg.ticks_per_scan, w.x(), w.y(),
                    plan.roomAt(w).c_str());
      }
      std::printf("graph: %d nodes, %zu rooms:", graph.nodeCount(), graph.rooms().size());
      for (const auto& r : graph.rooms()) std::printf(" '%s' (%zu nodes)", r.label.c_str(), r.nodes.size());
      std::printf("\ngraph: %d of %d room nodes (%d more than 0.3 m from a door) lie in the room their "
                  "label names\n", right, room_nodes, right_away);
      std::printf("%s", mismatches.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "home_slam_eval: %s\n", e.what());
    return 1;
  }
}
