// An occupancy grid of the floor (log-odds per cell) built from laser scans at known poses, and
// the likelihood field the scan matcher scores scans on.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "host/mapping/laser_scan.h"
#include "host/mapping/pose2.h"

namespace apprentice::mapping {

/// How scans update the grid.
struct GridParams {
  double resolution_m = 0.05;  ///< cell size
  double hit_log_odds = 0.9;   ///< added to the cell a beam ends in
  double miss_log_odds = -0.4; ///< added to each cell a beam passes through
  double min_log_odds = -4, max_log_odds = 4;  ///< clamp, so that the map can change its mind
  double occupied_log_odds = 0.5;  ///< above this a cell counts as occupied
};

/// A grid of width x height cells; cell (i, j) covers [origin + i r, origin + (i+1) r) in x and
/// likewise in y, map frame.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// A grid of `size_m` square metres centred on `center_m`, every cell unknown. Throws Error on
  /// a non-positive size or resolution.
  OccupancyGrid(const Eigen::Vector2d& center_m, double size_m, const GridParams& params = {});
  /// A grid with given cells (from a map file). Throws Error when sizes disagree.
  OccupancyGrid(const Eigen::Vector2d& origin_m, int width, int height, std::vector<float> log_odds,
                const GridParams& params);

  /// Enters one scan taken from `base_pose`: cells along each beam become freer, the cell it
  /// ends in more occupied. Beams without a return clear up to `free_range_m` (no further:
  /// a missing return says little beyond it); beams reading NaN are skipped.
  void insertScan(const Pose2& base_pose, const LaserScan& scan, double free_range_m = 4.0);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return params_.resolution_m; }
  const Eigen::Vector2d& origin_m() const { return origin_; }
  const GridParams& params() const { return params_; }
  /// True for a cell inside the grid.
  bool contains(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  /// The cell a point is in (may be outside the grid).
  Eigen::Vector2i cellOf(const Eigen::Vector2d& p_m) const;
  /// The centre of a cell.
  Eigen::Vector2d centerOf(int i, int j) const;
  /// Log-odds of a cell; 0 (unknown) outside the grid.
  float logOdds(int i, int j) const { return contains(i, j) ? cells_[j * width_ + i] : 0.f; }
  /// Occupied: log-odds above params().occupied_log_odds.
  bool occupied(int i, int j) const { return logOdds(i, j) > params_.occupied_log_odds; }
  /// Free: seen through (log-odds below minus the occupied threshold).
  bool free(int i, int j) const { return logOdds(i, j) < -params_.occupied_log_odds; }
  const std::vector<float>& cells() const { return cells_; }
  /// Where in a cell the laser's hits fell on average (the cell's centre when never hit).
  Eigen::Vector2d hitMean(int i, int j) const;
  /// Hits per cell and the sums of their offsets from the cell's centre, for the map file.
  const std::vector<float>& hitCounts() const { return hit_n_; }
  const std::vector<float>& hitOffsetsX() const { return hit_dx_; }
  const std::vector<float>& hitOffsetsY() const { return hit_dy_; }
  /// Restores the hits (from a map file); throws Error when the sizes differ from the cells'.
  void setHits(std::vector<float> counts, std::vector<float> sum_dx, std::vector<float> sum_dy);
  /// The smallest grid holding every known cell plus `margin_cells`, for storing.
  OccupancyGrid cropped(int margin_cells = 4) const;

 private:
  void add(int i, int j, float v);

  GridParams params_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0;
  std::vector<float> cells_;
  std::vector<float> hit_n_, hit_dx_, hit_dy_;  // per cell: hits, sums of offsets from the centre
};

/// The scan-matching score of a point: exp(-d^2 / (2 sigma^2)), d the distance from the point
/// to the mean of the laser hits in the nearest occupied cell. Using the hits' mean instead of
/// the cell's centre keeps the wall where the laser saw it, to well under a cell.
class LikelihoodField {
 public:
  LikelihoodField() = default;
  /// Builds the field of a grid (OpenCV's exact Euclidean distance transform with labels, for
  /// the nearest occupied cell of every cell).
  LikelihoodField(const OccupancyGrid& grid, double sigma_m = 0.05);
  /// The score of a point, 0 outside the grid or far from every occupied cell.
  double at(const Eigen::Vector2d& p_m) const {
    return atCell(static_cast<int>(std::floor((p_m.x() - origin_.x()) / resolution_)),
                  static_cast<int>(std::floor((p_m.y() - origin_.y()) / resolution_)), p_m);
  }
  /// The score of point p_m, which lies in cell (i, j).
  double atCell(int i, int j, const Eigen::Vector2d& p_m) const {
    if (i < 0 || j < 0 || i >= width_ || j >= height_) return 0;
    const size_t k = static_cast<size_t>(j) * width_ + i;
    if (!near_[k]) return 0;
    const double dx = p_m.x() - nearest_x_[k], dy = p_m.y() - nearest_y_[k];
    return std::exp(-(dx * dx + dy * dy) * inv_two_sigma2_);
  }
  /// True when the grid had seen the cell (or a neighbour) when the field was built: endpoints
  /// falling where the map has not been seen yet say nothing about the pose.
  bool known(const Eigen::Vector2d& p_m) const {
    const int i = static_cast<int>(std::floor((p_m.x() - origin_.x()) / resolution_));
    const int j = static_cast<int>(std::floor((p_m.y() - origin_.y()) / resolution_));
    return i >= 0 && j >= 0 && i < width_ && j < height_ && known_[static_cast<size_t>(j) * width_ + i] != 0;
  }
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return resolution_; }
  const Eigen::Vector2d& origin_m() const { return origin_; }
  bool empty() const { return near_.empty(); }

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 0.05;
  double inv_two_sigma2_ = 200;
  int width_ = 0, height_ = 0;
  std::vector<float> nearest_x_, nearest_y_;  // mean hit of the nearest occupied cell
  std::vector<uint8_t> near_;                 // an occupied cell within 4 sigma
  std::vector<uint8_t> known_;
};

}  // namespace apprentice::mapping
