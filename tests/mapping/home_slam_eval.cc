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
#include "host/mapping/map_file.h"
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
void plot(const std::string& path, const apprentice::mapping::OccupancyGrid& grid,
          const apprentice::mapping::NavigationGraph& graph, const apprentice::tour::TourOutcome& tour) {
  const int k = 4;  // pixels per cell
  cv::Mat img(grid.height() * k, grid.width() * k, CV_8UC3);
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i) {
      const uint8_t v = grid.occupied(i, j) ? 0 : grid.free(i, j) ? 255 : 190;
      cv::rectangle(img, cv::Rect(i * k, (grid.height() - 1 - j) * k, k, k), cv::Scalar(v, v, v), cv::FILLED);
    }
  auto px = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d c = (p - grid.origin_m()) / grid.resolution_m() * k;
    return cv::Point(static_cast<int>(c.x()), static_cast<int>(grid.height() * k - c.y()));
  };
  for (size_t i = 1; i < tour.truth.size(); ++i) {
    cv::line(img, px(tour.truth[i - 1].position_m()), px(tour.truth[i].position_m()), cv::Scalar(0, 170, 0), 1);
    cv::line(img, px(tour.estimate[i - 1].position_m()), px(tour.estimate[i].position_m()), cv::Scalar(220, 80, 0), 1);
  }
  for (const auto& e : graph.edges())
    cv::line(img, px(graph.node(e.a).pose.position_m()), px(graph.node(e.b).pose.position_m()), cv::Scalar(60, 60, 60), 2);
  const cv::Scalar palette[] = {{200, 120, 0}, {0, 140, 255}, {160, 0, 160}, {0, 160, 160}, {120, 80, 40}, {80, 0, 200}};
  for (int n = 0; n < graph.nodeCount(); ++n) {
    const auto& node = graph.node(n);
    const int room = graph.roomOf(n);
    cv::circle(img, px(node.pose.position_m()), node.door ? 8 : 6,
               node.door ? cv::Scalar(0, 0, 230) : palette[room % 6], cv::FILLED);
  }
  for (const auto& r : graph.rooms()) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int n : r.nodes) c += graph.node(n).pose.position_m();
    c /= static_cast<double>(r.nodes.size());
    cv::putText(img, r.label, px(c) + cv::Point(-30, -12), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 2);
  }
  if (!cv::imwrite(path, img)) throw apprentice::Error("cannot write the plot " + path);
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
    const auto graph = mapping::NavigationGraph::fromTrajectory(mapped.samples);
    if (!map_out.empty()) {
      mapping::HomeMap map;
      map.home_id = plan.id();
      map.home_name = plan.description().name();
      map.graph = graph;
      map.grid = mapped.grid;
      mapping::saveMap(map_out, map);
    }
    if (!plot_out.empty()) plot(plot_out, *mapped.grid, graph, mapped);
    // Scoring the rooms against the truth: the home position of each node (the map frame is the
    // robot's start pose) and the plan's room there.
    int right = 0, room_nodes = 0, right_away = 0;
    std::string mismatches;
    const auto& st = plan.description().robot_start();
    const sim::home::Pose2 start{st.x_m(), st.y_m(), st.theta_rad()};
    for (int n = 0; n < graph.nodeCount(); ++n) {
      if (graph.node(n).door) continue;
      ++room_nodes;
      const Eigen::Vector2d home_p = tour::toHome(start, graph.node(n).pose);
      if (graph.rooms()[graph.roomOf(n)].label != plan.roomAt(home_p)) {
        char line[256];
        std::snprintf(line, sizeof line, "graph: node %d at (%.2f, %.2f) is labelled '%s' but lies in '%s'\n", n,
                      home_p.x(), home_p.y(), graph.rooms()[graph.roomOf(n)].label.c_str(), plan.roomAt(home_p).c_str());
        mismatches += line;
        continue;
      }
      ++right;
      double to_door = 1e9;
      for (const auto& d : plan.description().doors())
        to_door = std::min(to_door, (home_p - Eigen::Vector2d(d.center().x_m(), d.center().y_m())).norm());
      if (to_door > 0.3) ++right_away;
    }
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
      if (!mapped.refined.empty()) {
        std::vector<double> rp, rh;
        for (size_t i = 0; i < mapped.refined.size(); ++i) {
          rp.push_back(std::hypot(mapped.refined[i].x_m - mapped.truth[i].x_m, mapped.refined[i].y_m - mapped.truth[i].y_m));
          rh.push_back(std::abs(mapping::wrapToPi_rad(mapped.refined[i].theta_rad - mapped.truth[i].theta_rad)) * 180 / M_PI);
        }
        const Stats a = stats(rp), b = stats(rh);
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
