// The simulated person who shows the robot round (thesis 6.2, the robot as a guest on a tour):
// walks a route of the home at walking speed, waits when the robot falls behind, says "door"
// when passing a door and names rooms on the way. A person tracker stands for the robot's
// person detector: range and bearing of the person from the base, with noise.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "sim/home/floor_plan.h"

namespace apprentice::sim::home {

/// How the person walks.
struct PersonParams {
  double walking_speed_mps = 0.8;  ///< a slow walk, as when guiding someone
  double wait_distance_m = 2.0;    ///< stops while the robot is further than this away
  double resume_distance_m = 1.5;  ///< walks on once the robot is this close again
  double leg_radius_m = 0.15;      ///< what the laser sees: both legs as one circle
};

/// Something the person said, with where they stood when saying it.
struct Utterance {
  double time_s = 0;         ///< simulated time
  bool door = false;         ///< "a door is here"
  std::string room;          ///< non-empty: "this is the <room>"
  Eigen::Vector2d position_m;  ///< where the person stood (ground truth; for scoring)
};

class WalkingPerson {
 public:
  /// Starts at the route's first waypoint. Throws Error on bad parameters.
  WalkingPerson(const apprentice::home::Route& route, const PersonParams& params);

  /// Advances by dt_s; `robot_position_m` is where the robot is (the person looks back).
  /// Returns what the person said during the step (usually nothing).
  std::vector<Utterance> step(double dt_s, const Eigen::Vector2d& robot_position_m);

  /// True position (for the simulator, the laser and scoring).
  const Eigen::Vector2d& position_m() const { return position_; }
  /// True once the last waypoint is reached.
  bool done() const { return next_ >= route_.waypoints_size(); }
  double time_s() const { return time_s_; }
  /// Metres walked so far.
  double walked_m() const { return walked_m_; }
  const PersonParams& params() const { return params_; }

 private:
  std::vector<Utterance> arrive(int waypoint);

  apprentice::home::Route route_;
  PersonParams params_;
  Eigen::Vector2d position_;
  int next_ = 1;
  bool waiting_ = false;
  double time_s_ = 0;
  double walked_m_ = 0;
  bool said_first_ = false;
};

/// Range and bearing of the person from the base, as the robot's person detector gives them.
struct PersonSighting {
  bool seen = false;
  double range_m = 0;      ///< from the base's centre
  double bearing_rad = 0;  ///< relative to the base's heading, counter-clockwise positive
};

/// The person detector (a leg detector on the laser, in a real robot): sees the person within
/// its range and field of view when no wall is between, with Gaussian noise.
class PersonTracker {
 public:
  struct Params {
    double range_sigma_m = 0.03;
    double bearing_sigma_rad = 0.02;
    double max_range_m = 6.0;
  };
  PersonTracker(const FloorPlan& plan, const Params& params, uint64_t seed);
  PersonTracker(const FloorPlan& plan, uint64_t seed) : PersonTracker(plan, Params{}, seed) {}
  /// One sighting from the base's true pose of the person's true position.
  PersonSighting sight(const Pose2& base, const Eigen::Vector2d& person_m);

 private:
  const FloorPlan& plan_;
  Params params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace apprentice::sim::home
