// Scan-to-map matching: the pose at which a scan's endpoints best fit a likelihood field, found
// by a correlative search (every pose of a window on the grid's cells and a few headings,
// Olson 2009's brute force, without its multi-resolution tables) and refined by a pattern
// search. A weak prior keeps the pose near the odometric prediction where
// the scan alone cannot decide (a long featureless corridor).
#pragma once
#include <vector>

#include <Eigen/Core>

#include "host/mapping/occupancy_grid.h"
#include "host/mapping/pose2.h"

namespace apprentice::mapping {

/// The search window and the prior.
struct MatchParams {
  double window_xy_m = 0.15;       ///< +- this round the prediction, in x and y
  double window_theta_rad = 0.07;  ///< +- this round the prediction (4 degrees)
  double step_theta_rad = 0.00873; ///< heading step of the correlative search (0.5 degrees)
  int refine_iterations = 4;       ///< pattern-search halvings after the grid search
  double prior_sigma_xy_m = 0.1;   ///< the prior's standard deviations round the prediction
  double prior_sigma_theta_rad = 0.1;
  double prior_weight = 0.02;      ///< prior penalty per unit of squared Mahalanobis distance
  /// Position directions along which the score's curvature at the best pose is below this keep
  /// the prediction (a corridor seen without its ends). 0 turns it off. Per square metre.
  double min_curvature = 80;
  double curvature_step_m = 0.02;  ///< finite-difference step for the curvature
};

/// The outcome of one match.
struct MatchResult {
  Pose2 pose;         ///< the best pose, map frame
  double score = 0;   ///< mean field value at the endpoints there, in [0, 1]
  int points = 0;     ///< endpoints used
  int degenerate_directions = 0;  ///< 0, 1 or 2 position directions the scan did not fix
};

/// Matches scan endpoints (base frame) to the field round `prediction`.
MatchResult matchScan(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points_base,
                      const Pose2& prediction, const MatchParams& params = {});

/// The mean field value of the endpoints at a pose.
double scoreAt(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points_base,
               const Pose2& pose);

}  // namespace apprentice::mapping
