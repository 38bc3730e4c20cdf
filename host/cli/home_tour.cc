// The tour of the simulated home joined to the host's estimate: see home_tour.h.
#include "host/cli/home_tour.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::tour {

hm::Pose2 robotStart(const hm::FloorPlan& plan) {
  const auto& s = plan.description().robot_start();
  return {s.x_m(), s.y_m(), s.theta_rad()};
}

double pathLength_m(const std::vector<mp::Pose2>& poses) {
  double length = 0;
  for (size_t i = 1; i < poses.size(); ++i) length += mp::distance_m(poses[i - 1], poses[i]);
  return length;
}

TourOutcome runTour(const hm::FloorPlan& plan, const TourConfig& cfg, const mp::OccupancyGrid* map) {
  const auto& d = plan.description();
  const hm::Pose2 start{d.robot_start().x_m(), d.robot_start().y_m(), d.robot_start().theta_rad()};
  hm::DiffDriveBase base(plan, start, cfg.base, cfg.seed * 3 + 1);
  hm::LaserScanner laser(plan, cfg.laser, cfg.seed * 3 + 2);
  hm::PersonTracker tracker(plan, cfg.seed * 3 + 3);
  const auto& route = plan.route(cfg.route);
  std::optional<hm::WalkingPerson> person(std::in_place, route, hm::PersonParams{});

  mp::WheelOdometry odometry({cfg.base.wheel_radius_m, cfg.base.track_m, cfg.base.ticks_per_rev});
  mp::PersonFollower follower;
  mp::TourRecorder recorder;
  std::optional<mp::LaserSlam> slam;
  std::optional<mp::MapLocalizer> localizer;
  if (map) localizer.emplace(*map, mp::Pose2{}, cfg.localizer);
  else slam.emplace(cfg.slam);

  TourOutcome out;
  const bool trace = std::getenv("APPRENTICE_TOUR_TRACE") != nullptr;
  mp::Pose2 estimate, odom_at_scan;
  double walked_before = 0;
  double done_at_s = -1;
  for (long tick = 0;; ++tick) {
    const double t = tick * cfg.dt_s;
    if (t > cfg.max_time_s) break;
    if (person->done()) {
      // The last lap ends once the robot has caught up and stopped (or after 15 s).
      if (cfg.duration_s <= 0 || t >= cfg.duration_s) {
        if (done_at_s < 0) done_at_s = t;
        if ((t - done_at_s > 1.0 && base.speed_mps() == 0) || t - done_at_s > 15) {
          out.finished = true;
          break;
        }
      } else {
      walked_before += person->walked_m();
      ++out.laps;
      // The next lap: a closed route (ending within a metre of its start) again from where the
      // last lap ended; an open one walked back the way it came. Never a leg the route lacks.
      apprentice::home::Route lap = route;
      const auto& first = route.waypoints(0).position();
      const bool closed = std::hypot(person->position_m().x() - first.x_m(),
                                     person->position_m().y() - first.y_m()) < 1.0;
      if (!closed && out.laps % 2 == 1)
        std::reverse(lap.mutable_waypoints()->begin(), lap.mutable_waypoints()->end());
      lap.mutable_waypoints(0)->mutable_position()->set_x_m(person->position_m().x());
      lap.mutable_waypoints(0)->mutable_position()->set_y_m(person->position_m().y());
      person.emplace(lap, hm::PersonParams{});
      }
    } else if (cfg.duration_s > 0 && t >= cfg.duration_s) {
      out.finished = true;
      break;
    }
    odometry.update(base.encoders().left_ticks, base.encoders().right_ticks);
    const auto seen = tracker.sight(base.truePose(), person->position_m());
    const mp::PersonSighting sighting{seen.seen, seen.range_m, seen.bearing_rad};
    // The estimate between scans: the last scan's estimate moved on by odometry.
    const mp::Pose2 now = mp::compose(estimate, mp::between(odom_at_scan, odometry.pose()));
    recorder.saw(now, sighting);
    for (const auto& u : person->step(cfg.dt_s, base.truePose().position_m()))
      {
        recorder.heard(u.door, u.room, now, sighting);
        if (trace)
          std::fprintf(stderr, "heard t %.1f door %d room '%s' person %.2f %.2f seen %d anchor(home) %.2f %.2f\n", t, u.door,
                       u.room.c_str(), u.position_m.x(), u.position_m.y(), sighting.seen,
                       mp::transformPoint(toMapping(start), recorder.lastAnchor_m()).x(),
                       mp::transformPoint(toMapping(start), recorder.lastAnchor_m()).y());
      }
    if (tick % cfg.ticks_per_scan == 0) {
      std::vector<hm::LaserTarget> legs;
      if (cfg.person_in_laser) legs.push_back({person->position_m(), person->params().leg_radius_m});
      const auto s = laser.scan(base.truePose(), legs);
      mp::LaserScan scan{s.angle_min_rad, s.angle_increment_rad, s.max_range_m,
                         s.mount_forward_m, s.ranges_m};
      // The person is no part of the map: drop the beams that end on them.
      if (sighting.seen && cfg.mask_person)
        mp::maskAround(scan, {sighting.range_m * std::cos(sighting.bearing_rad),
                              sighting.range_m * std::sin(sighting.bearing_rad)}, 0.45);
      estimate = slam ? slam->addScan(odometry.pose(), scan) : localizer->update(odometry.pose(), scan);
      odom_at_scan = odometry.pose();
      recorder.addPose(estimate);
      out.estimate.push_back(estimate);
      out.truth.push_back(mp::between(toMapping(start), toMapping(base.truePose())));
    }
    // The follower steers on odometry: smooth and consistent over the few metres of path it keeps,
    // where a corrected estimate may jump.
    const mp::BaseCommand cmd = follower.update(odometry.pose(), sighting, cfg.dt_s);
    if (trace && tick % 50 == 0)
      std::fprintf(stderr, "t %6.1f truth %6.2f %6.2f %6.2f est(home) %6.2f %6.2f person %6.2f %6.2f seen %d path %5.2f cmd %5.2f %5.2f bumps %d target %5.2f %5.2f crumbs %zu front %5.2f %5.2f\n",
                   t, base.truePose().x_m, base.truePose().y_m, base.truePose().theta_rad,
                   toHome(start, estimate).x(), toHome(start, estimate).y(), person->position_m().x(),
                   person->position_m().y(), sighting.seen, follower.pathLength_m(), cmd.speed_mps,
                   cmd.turn_rate_radps, base.bumpCount(), follower.target_m().x(), follower.target_m().y(),
                   follower.path().size(), follower.path().empty() ? 0.0 : follower.path().front().x(),
                   follower.path().empty() ? 0.0 : follower.path().front().y());
    base.step(cfg.dt_s, cmd.speed_mps, cmd.turn_rate_radps);
    out.time_s = t;
  }
  out.walked_m = walked_before + person->walked_m();
  out.bumps = base.bumpCount();
  out.samples = recorder.samples();
  if (slam) {
    if (cfg.refine_passes > 0) out.refined = slam->refine(cfg.refine_passes, &cfg.localizer);
    out.grid = slam->grid().cropped();
    out.rejected_matches = slam->rejectedMatches();
  } else {
    out.rejected_matches = localizer->rejectedMatches();
  }
  return out;
}


TourRoute resolveRoute(const hm::FloorPlan& plan, const std::string& name_or_file) {
  const auto& routes = plan.description().routes();
  for (const auto& r : routes)
    if (r.name() == name_or_file) return {plan, name_or_file};
  if (!std::filesystem::is_regular_file(name_or_file)) {
    std::string list;
    for (const auto& r : routes) list += (list.empty() ? "'" : ", '") + r.name() + "'";
    throw Error("home '" + plan.id() + "': unknown route '" + name_or_file + "' (the home's routes: " +
                (list.empty() ? "none" : list) + ") and no route file of that name");
  }
  apprentice::home::Route route;
  readJsonFile(name_or_file, route);
  if (route.name().empty()) route.set_name(std::filesystem::path(name_or_file).stem().string());
  // The home with this route in it is validated as a whole: the route is checked exactly as the
  // home's own routes are.
  apprentice::home::Home home = plan.description();
  bool replaced = false;
  for (auto& r : *home.mutable_routes())
    if (r.name() == route.name()) r = route, replaced = true;
  if (!replaced) *home.add_routes() = route;
  try {
    return {hm::FloorPlan(home), route.name()};
  } catch (const Error& e) {
    throw Error("route file " + name_or_file + ": " + e.what());
  }
}

mp::HomeMap mapOfTour(const hm::FloorPlan& plan, const TourOutcome& tour, const mp::GraphBuildParams& params) {
  if (!tour.grid) throw Error("the tour made no map (it localized against one)");
  mp::HomeMap map;
  map.home_id = plan.id();
  map.home_name = plan.description().name();
  map.graph = mp::NavigationGraph::fromTrajectory(tour.samples, params);
  map.grid = tour.grid;
  return map;
}

ErrorStats errorStats(std::vector<double> v) {
  ErrorStats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x, s.rms += x * x, s.max = std::max(s.max, x);
  s.mean /= static_cast<double>(v.size());
  s.rms = std::sqrt(s.rms / static_cast<double>(v.size()));
  std::sort(v.begin(), v.end());
  s.p95 = v[static_cast<size_t>(0.95 * static_cast<double>(v.size() - 1))];
  return s;
}

RoomScore scoreRooms(const hm::FloorPlan& plan, const mp::NavigationGraph& graph) {
  RoomScore score;
  const hm::Pose2 start = robotStart(plan);
  for (int n = 0; n < graph.nodeCount(); ++n) {
    if (graph.node(n).door) continue;
    ++score.room_nodes;
    const Eigen::Vector2d home_p = toHome(start, graph.node(n).pose);
    double to_door = 1e9;
    for (const auto& d : plan.description().doors())
      to_door = std::min(to_door, (home_p - Eigen::Vector2d(d.center().x_m(), d.center().y_m())).norm());
    const bool away = to_door > 0.3;  // a node in a doorway may fall either side of the door mark
    if (away) ++score.away_from_doors;
    const std::string& label = graph.rooms()[graph.roomOf(n)].label;
    const std::string truth = plan.roomAt(home_p);
    if (label == truth) {
      ++score.in_labelled_room;
      if (away) ++score.away_and_in_labelled_room;
      continue;
    }
    char line[256];
    std::snprintf(line, sizeof line, "node %d at (%.2f, %.2f) is labelled '%s' but lies in '%s'", n,
                  home_p.x(), home_p.y(), label.c_str(), truth.c_str());
    score.misplaced.push_back(line);
  }
  return score;
}

}  // namespace apprentice::tour
