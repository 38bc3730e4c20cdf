// A tour of the simulated home: the person walks a route, the base follows, the host's SLAM
// (or localizer against a given grid) estimates the pose from the encoders, the laser and the
// person detector only, and the recorder collects the samples of the navigation graph. The
// simulator's truth is kept beside the estimate, for scoring only. It joins sim/home and
// host/mapping, which no library below the command line may: `apprentice map follow`, the
// mapping tests and home_slam_eval all use this one copy (library apprentice_home_tour).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/mapping/home_map.h"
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

/// What a tour produced: the robot's own estimate and the samples of the graph, and beside them
/// the simulator's truth, which only scoring reads.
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

  /// Scan i's position error against the truth, metres (scoring).
  double positionError_m(size_t i) const {
    return std::hypot(estimate[i].x_m - truth[i].x_m, estimate[i].y_m - truth[i].y_m);
  }
  /// Scan i's heading error against the truth, radians (scoring).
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

/// A simulator pose as a host pose (the same numbers; the frames are the caller's business).
inline mp::Pose2 toMapping(const hm::Pose2& p) { return {p.x_m, p.y_m, p.theta_rad}; }

/// Where the robot starts in the home: the origin of the map frame of every tour.
hm::Pose2 robotStart(const hm::FloorPlan& plan);

/// Home-frame pose of a map-frame pose: the map frame is the robot's start pose.
inline Eigen::Vector2d toHome(const hm::Pose2& start, const mp::Pose2& p) {
  return mp::transformPoint(toMapping(start), p.position_m());
}


/// Length of a path through the poses, metres.
double pathLength_m(const std::vector<mp::Pose2>& poses);

/// Walks a tour. With `map` the robot localizes against it (MapLocalizer, starting at the map
/// frame's origin, i.e. the home's robot_start); without, it maps (LaserSlam). `plan` must hold
/// the route `cfg.route` (FloorPlan::route throws Error naming the known routes otherwise).
/// APPRENTICE_TOUR_TRACE=1 in the environment prints a line a second and every remark on stderr.
TourOutcome runTour(const hm::FloorPlan& plan, const TourConfig& cfg,
                    const mp::OccupancyGrid* map = nullptr);

/// A route to walk and the plan that holds it.
struct TourRoute {
  hm::FloorPlan plan;  ///< the home, with the route among its routes
  std::string name;    ///< the route's name in it
};

/// The route `name_or_file` of the home: one of its routes by name, or else a route file (an
/// apprentice.home.Route as protobuf JSON), checked against the home as the home's own routes
/// are (waypoints in the rooms they name, doors where they say "door", no leg through a wall).
/// A file's route replaces the home's route of the same name; without a name it is named after
/// the file. Throws Error for a name that is neither a route nor a file ("home 'h': unknown
/// route 'x' (the home's routes: a, b) and no route file of that name"), an unreadable route
/// file, or one the home refuses (prefixed "route file PATH: ").
TourRoute resolveRoute(const hm::FloorPlan& plan, const std::string& name_or_file);

/// The map a mapping tour taught (6.2): the navigation graph from the estimated trajectory with
/// the person's door marks and room names, the SLAM grid, the home's id and name. Throws Error
/// when the tour made no grid (a localization tour) or the person's remarks contradict the
/// graph (NavigationGraph::partitionRooms).
mp::HomeMap mapOfTour(const hm::FloorPlan& plan, const TourOutcome& tour,
                      const mp::GraphBuildParams& params = {});

/// Summary figures of a set of errors.
struct ErrorStats {
  double mean = 0, rms = 0, p95 = 0, max = 0;
};
/// Mean, RMS, 95th percentile and maximum of the values (zeros when there are none).
ErrorStats errorStats(std::vector<double> values);

/// The graph's rooms scored against the simulator's plan (truth: for scoring only). The map
/// frame is the robot's start pose, so a node's home position is robotStart composed with it.
struct RoomScore {
  int room_nodes = 0;            ///< nodes that are not door nodes
  int in_labelled_room = 0;      ///< of them, in the plan's room of the label their room has
  int away_from_doors = 0;       ///< room nodes more than 0.3 m from every door's centre
  int away_and_in_labelled_room = 0;  ///< of those, in the room their label names
  std::vector<std::string> misplaced;  ///< "node 3 at (1.20, 4.00) is labelled 'a' but lies in 'b'"
};
/// Scores a partitioned graph's rooms against the plan.
RoomScore scoreRooms(const hm::FloorPlan& plan, const mp::NavigationGraph& graph);

}  // namespace apprentice::tour
