// Mapping and localization from the laser and the wheel odometry (thesis 6.2 uses a line-feature
// SLAM; Debian has no 2-D laser SLAM library, so this is an occupancy grid with scan-to-map
// matching): LaserSlam builds the grid incrementally while the robot follows the person, each
// scan matched to the map so far before it is entered (no pose graph, no loop closure beyond
// what matching to the old map gives). MapLocalizer tracks the pose against a stored grid.
#pragma once
#include <vector>

#include "host/mapping/laser_scan.h"
#include "host/mapping/occupancy_grid.h"
#include "host/mapping/scan_matcher.h"

namespace apprentice::mapping {

struct SlamParams {
  GridParams grid;
  double grid_size_m = 24;          ///< the square the map may grow in, centred on the start
  double field_sigma_m = 0.05;       ///< likelihood-field fall-off
  MatchParams match;
  int beam_stride = 2;              ///< match every n-th beam (all beams enter the map)
  double min_match_score = 0.25;    ///< below this the match is distrusted: odometry is kept
  double insert_distance_m = 0.1;   ///< enter a scan after moving this far ...
  double insert_angle_rad = 0.05;   ///< ... or turning this much since the last entered scan
  int field_refresh_inserts = 2;    ///< rebuild the likelihood field every n entered scans
};

struct LocalizerParams {
  double field_sigma_m = 0.05;
  MatchParams match;
  int beam_stride = 2;
  double min_match_score = 0.25;
  /// The most a single scan may move the pose away from the odometric prediction, in position
  /// and heading (0: no limit). Odometry drifts by well under a millimetre per scan, so larger
  /// corrections in one scan are mostly a poor match (a doorway, the person in the way); a
  /// real offset is still taken out within a few scans.
  double max_correction_m = 0.005;
  double max_correction_rad = 0.005;
  /// The window of a search for the pose anywhere near a hint (initialize()).
  double init_window_xy_m = 1.0;
  double init_window_theta_rad = 0.5;
};

/// Incremental grid SLAM. The map frame is the pose of the first scan.
class LaserSlam {
 public:
  /// Throws Error on bad parameters.
  explicit LaserSlam(const SlamParams& params = {});
  /// One scan with the odometry pose at the same time; returns the estimated pose, map frame.
  const Pose2& addScan(const Pose2& odometry, const LaserScan& scan);
  /// The current estimate, map frame.
  const Pose2& pose() const { return pose_; }
  const OccupancyGrid& grid() const { return grid_; }
  /// The score of the last match (0 before the first).
  double lastScore() const { return last_score_; }
  /// Scans whose match was distrusted (odometry kept).
  int rejectedMatches() const { return rejected_; }
  int scans() const { return scans_; }

  /// Refines the map once the tour is over: every scan is matched again, in order, against the
  /// whole map (it was matched against the map so far when it came), and the grid is rebuilt
  /// from those poses; `passes` times. Early scans gain from what was seen later, which takes
  /// distortion out of the map. Returns the refined trajectory, one pose per scan. The scans
  /// are kept for this (about 3 kB each).
  std::vector<Pose2> refine(int passes = 1, const LocalizerParams* params = nullptr);
  /// The poses the scans were entered at, one per scan (refined after refine()).
  const std::vector<Pose2>& trajectory() const { return trajectory_; }

 private:
  void insert(const Pose2& pose, const LaserScan& scan);

  SlamParams params_;
  std::vector<Pose2> odometry_, trajectory_;
  std::vector<LaserScan> scans_kept_;
  OccupancyGrid grid_;
  LikelihoodField field_;
  Pose2 pose_, last_odom_, last_insert_;
  bool started_ = false;
  int scans_ = 0, inserts_since_field_ = 0, rejected_ = 0;
  double last_score_ = 0;
};


/// Tracks the robot's pose against a stored grid: odometry predicts, a scan match corrects.
class MapLocalizer {
 public:
  /// Throws Error on an empty grid.
  MapLocalizer(const OccupancyGrid& map, const Pose2& initial_pose, const LocalizerParams& params = {});
  /// Searches a wide window round `hint` with this scan (a robot put down roughly where it is);
  /// returns the match score.
  double initialize(const Pose2& hint, const Pose2& odometry, const LaserScan& scan);
  /// One scan with the odometry pose at the same time; returns the estimated pose, map frame.
  const Pose2& update(const Pose2& odometry, const LaserScan& scan);
  const Pose2& pose() const { return pose_; }
  double lastScore() const { return last_score_; }
  int rejectedMatches() const { return rejected_; }

 private:
  LocalizerParams params_;
  LikelihoodField field_;
  Pose2 pose_, last_odom_;
  bool started_ = false;
  double last_score_ = 0;
  int rejected_ = 0;
};

}  // namespace apprentice::mapping
