// Runs a tour in the simulated home: the person walks a route, the base follows, the host's
// SLAM (or localizer against a given grid) estimates the pose from the encoders and the laser
// only, and the recorder collects the samples of the navigation graph. The simulator's truth is
// kept beside the estimate for scoring. Used by the mapping tests and home_slam_eval; it joins
// sim/ and host/, so it lives with the tests, never in either library.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "host/mapping/laser_scan.h"
#include "host/mapping/laser_slam.h"
#include "host/mapping/navigation_graph.h"
#include "host/mapping/occupancy_grid.h"
#include "host/mapping/person_following.h"
#include "sim/home/diff_drive_base.h"
#include "sim/home/floor_plan.h"
#include "sim/home/laser_scanner.h"
#include "sim/home/walking_person.h"

namespace apprentice::tour {

namespace hm = apprentice::sim::home;
namespace mp = apprentice::mapping;

struct TourConfig {
  std::string route = "patrol";
  double duration_s = 0;        ///< 0: walk the route once; else walk it over and over this long
                                ///< (a closed route from where the last lap ended, an open one
                                ///< back and forth)
  uint64_t seed = 1;            ///< seeds the encoders, the laser and the person detector
  double dt_s = 0.02;           ///< control period (50 Hz)
  int ticks_per_scan = 5;       ///< laser at 10 Hz
  bool person_in_laser = true;  ///< the person's legs show in the scans
  bool mask_person = true;      ///< the host drops the beams ending near the detected person
  int refine_passes = 0;        ///< LaserSlam::refine after a mapping tour (off: see docs/mapping.md)
  hm::BaseParams base;
  hm::LaserParams laser;
  mp::SlamParams slam;
  mp::LocalizerParams localizer;
  double max_time_s = 1800;     ///< gives up a tour the base cannot finish (stuck)
};

struct TourOutcome {
  std::vector<mp::TrajectorySample> samples;  ///< the estimated trajectory with remarks, map frame
  std::vector<mp::Pose2> estimate;            ///< per scan, map frame
  std::vector<mp::Pose2> truth;               ///< per scan, the true pose in the map frame
  std::optional<mp::OccupancyGrid> grid;      ///< the SLAM map (mapping runs only)
  std::vector<mp::Pose2> refined;             ///< the trajectory after LaserSlam::refine
  double time_s = 0;
  double walked_m = 0;   ///< by the person
  int bumps = 0;
  int laps = 0;
  bool finished = false;
  int rejected_matches = 0;

  double positionError_m(size_t i) const {
    return std::hypot(estimate[i].x_m - truth[i].x_m, estimate[i].y_m - truth[i].y_m);
  }
  double headingError_rad(size_t i) const {
    return std::abs(mp::wrapToPi_rad(estimate[i].theta_rad - truth[i].theta_rad));
  }
  double maxPositionError_m() const {
    double m = 0;
    for (size_t i = 0; i < truth.size(); ++i) m = std::max(m, positionError_m(i));
    return m;
  }
  double maxHeadingError_rad() const {
    double m = 0;
    for (size_t i = 0; i < truth.size(); ++i) m = std::max(m, headingError_rad(i));
    return m;
  }
  double maxRefinedError_m() const {
    double m = 0;
    for (size_t i = 0; i < refined.size(); ++i)
      m = std::max(m, std::hypot(refined[i].x_m - truth[i].x_m, refined[i].y_m - truth[i].y_m));
    return m;
  }
  double rmsPositionError_m() const {
    double s = 0;
    for (size_t i = 0; i < truth.size(); ++i) s += positionError_m(i) * positionError_m(i);
    return truth.empty() ? 0 : std::sqrt(s / truth.size());
  }
};

inline mp::Pose2 toMapping(const hm::Pose2& p) { return {p.x_m, p.y_m, p.theta_rad}; }

/// Home-frame pose of a map-frame pose: the map frame is the robot's start pose.
inline Eigen::Vector2d toHome(const hm::Pose2& start, const mp::Pose2& p) {
  return mp::transformPoint(toMapping(start), p.position_m());
}

/// Walks a tour. With `map` the robot localizes against it (MapLocalizer, starting at the map
/// frame's origin, i.e. the home's robot_start); without, it maps (LaserSlam).
inline TourOutcome runTour(const hm::FloorPlan& plan, const TourConfig& cfg,
                           const mp::OccupancyGrid* map = nullptr) {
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

}  // namespace apprentice::tour
