// Following the person on the tour (thesis 6.2): a controller that drives the base along the
// path the person walked, keeping about a metre behind, and a recorder that turns the robot's
// estimated trajectory and what the person said into the samples the navigation graph is built
// from. Both read only the robot's own pose estimate and its person detector (range and bearing
// of the person), never the simulator's truth.
#pragma once
#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "host/mapping/navigation_graph.h"
#include "host/mapping/pose2.h"

namespace apprentice::mapping {

/// Range and bearing of the person from the base's centre, from the person detector.
struct PersonSighting {
  bool seen = false;
  double range_m = 0;
  double bearing_rad = 0;  ///< relative to the base's heading, counter-clockwise positive
};

/// A velocity command for the base.
struct BaseCommand {
  double speed_mps = 0;
  double turn_rate_radps = 0;
};

struct FollowParams {
  double follow_distance_m = 1.0;  ///< along the person's path
  double lookahead_m = 0.5;        ///< pure-pursuit look-ahead on the path
  double max_speed_mps = 0.6;
  double max_turn_rate_radps = 1.2;
  double speed_gain = 1.5;         ///< per metre of path beyond the follow distance, on top of
                                   ///< the person's own speed
  double turn_gain = 2.0;          ///< per radian of heading error
  double turn_in_place_rad = 1.0;  ///< heading errors above this turn on the spot
  double crumb_spacing_m = 0.15;   ///< a path point is kept every this far
  double reached_m = 0.25;         ///< a path point this close is passed
};

/// Drives along the person's path (breadcrumbs) rather than straight at them, so that the base
/// goes through doors where the person did instead of cutting the corner into the frame.
class PersonFollower {
 public:
  explicit PersonFollower(const FollowParams& params = {});
  /// One control step: the robot's pose (any frame that is consistent over a few metres, e.g.
  /// odometry or the SLAM estimate) and the latest sighting. When the person is out of sight
  /// (round a corner) it drives on to where they were last seen, and stops there.
  /// `dt_s` is the time since the last call (for the person's walking speed, fed forward).
  BaseCommand update(const Pose2& robot, const PersonSighting& sighting, double dt_s);
  /// The person's walking speed along their path as estimated, m/s.
  double personSpeed_mps() const { return person_speed_mps_; }
  /// Path length from the robot to the person, metres (0 when no path).
  double pathLength_m() const { return path_length_m_; }
  /// The path point the last command steered at, and the path's points (for plots and traces).
  const Eigen::Vector2d& target_m() const { return target_; }
  const std::deque<Eigen::Vector2d>& path() const { return crumbs_; }

 private:
  FollowParams params_;
  std::deque<Eigen::Vector2d> crumbs_;
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d smoothed_ = Eigen::Vector2d::Zero();
  bool has_smoothed_ = false;
  double person_speed_mps_ = 0;
  double walked_since_ = 0;   // path laid since the speed was last updated
  double time_since_ = 0;
  double path_length_m_ = 0;
};

/// Where a sighting puts the person, in the frame `robot` is in.
Eigen::Vector2d personPosition(const Pose2& robot, const PersonSighting& sighting);

/// Collects the tour: the estimated poses and what the person said, for
/// NavigationGraph::fromTrajectory. The person speaks where they stand, ahead of the robot, so
/// each remark is anchored at the person's position (from the estimate and the sighting) and
/// attached to the trajectory when the robot passes that spot: "door" then marks the sample in
/// the doorway, and a room name a sample inside that room.
class TourRecorder {
 public:
  /// `pass_radius_m`: the robot passes an anchor when its distance, after coming within this,
  /// starts to grow again.
  explicit TourRecorder(double pass_radius_m = 0.5);
  /// The person detector's latest sighting (call at the control rate): where the person was
  /// last seen anchors a remark made out of sight (round the door frame, say).
  void saw(const Pose2& robot, const PersonSighting& sighting);
  /// The person said something; `robot` is the estimate at that moment. Anchored at the
  /// person's position from the sighting, else where they were last seen, else at the robot.
  void heard(bool door, const std::string& room, const Pose2& robot, const PersonSighting& sighting);
  /// One pose of the estimated trajectory (call at the scan rate).
  void addPose(const Pose2& robot);
  /// The samples so far (remarks not yet reached are left out).
  const std::vector<TrajectorySample>& samples() const { return samples_; }
  /// Where the latest remark was anchored (for traces).
  Eigen::Vector2d lastAnchor_m() const { return last_anchor_; }
  /// Remarks heard but not yet attached.
  int pending() const { return static_cast<int>(pending_.size()); }

 private:
  struct Remark {
    bool door;
    std::string room;
    Eigen::Vector2d at;
    double closest_m;
  };
  double pass_radius_m_;
  bool seen_ever_ = false;
  Eigen::Vector2d last_seen_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d last_anchor_ = Eigen::Vector2d::Zero();
  std::deque<Remark> pending_;
  std::vector<TrajectorySample> samples_;
};

}  // namespace apprentice::mapping
