// The simulated 2-D laser scanner (a SICK LMS200-like scanner mounted low at the front of the
// base, thesis 5.2.1): rays cast against the floor plan, and against the person's legs, with
// range noise and a maximum range.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "sim/home/floor_plan.h"

namespace apprentice::sim::home {

/// The scanner's geometry and errors.
struct LaserParams {
  double field_of_view_rad = M_PI;         ///< 180 degrees (the LMS200) or 2 pi for 360
  double angular_resolution_rad = M_PI / 360;  ///< 0.5 degrees
  double max_range_m = 8.0;                ///< LMS200 in its 8 m mode
  double range_sigma_m = 0.01;             ///< Gaussian range noise, standard deviation
  double mount_forward_m = 0.2;            ///< ahead of the base's centre, on its axis
};

/// One scan: beam i looks along angle_min_rad + i * angle_increment_rad relative to the base's
/// heading (from the scanner's position). A beam that hits nothing within range reads
/// +infinity.
struct LaserScanData {
  double angle_min_rad = 0;
  double angle_increment_rad = 0;
  double max_range_m = 0;
  double mount_forward_m = 0;
  std::vector<double> ranges_m;
};

/// A circle that the laser sees besides the floor plan: the person's legs.
struct LaserTarget {
  Eigen::Vector2d center_m;
  double radius_m = 0.15;
};

class LaserScanner {
 public:
  /// Throws Error on a non-positive field of view, resolution or range, or a negative sigma.
  LaserScanner(const FloorPlan& plan, const LaserParams& params, uint64_t seed);

  /// Scans from the base at `base_pose` (true pose). Beams that hit a target before the plan
  /// read the target.
  LaserScanData scan(const Pose2& base_pose, const std::vector<LaserTarget>& targets = {});

  /// Number of beams per scan.
  int beamCount() const { return beams_; }
  const LaserParams& params() const { return params_; }

 private:
  const FloorPlan& plan_;
  LaserParams params_;
  int beams_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace apprentice::sim::home
