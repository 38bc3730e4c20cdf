#include "host/mapping/occupancy_grid.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::mapping {

OccupancyGrid::OccupancyGrid(const Eigen::Vector2d& center, double size_m, const GridParams& params)
    : params_(params) {
  if (!(params.resolution_m > 0) || !(size_m > params.resolution_m))
    throw Error("occupancy grid: size_m and resolution_m must be > 0 (size above the resolution)");
  width_ = height_ = static_cast<int>(std::ceil(size_m / params.resolution_m));
  origin_ = center - Eigen::Vector2d::Constant(width_ * params.resolution_m / 2);
  cells_.assign(static_cast<size_t>(width_) * height_, 0.f);
}

OccupancyGrid::OccupancyGrid(const Eigen::Vector2d& origin, int width, int height,
                             std::vector<float> log_odds, const GridParams& params)
    : params_(params), origin_(origin), width_(width), height_(height), cells_(std::move(log_odds)) {
  if (!(params.resolution_m > 0)) throw Error("occupancy grid: resolution_m must be > 0");
  if (width <= 0 || height <= 0 || cells_.size() != static_cast<size_t>(width) * height)
    throw Error("occupancy grid: " + std::to_string(cells_.size()) + " cells for " +
                std::to_string(width) + " x " + std::to_string(height));
}

Eigen::Vector2i OccupancyGrid::cellOf(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - origin_.x()) / params_.resolution_m)),
          static_cast<int>(std::floor((p.y() - origin_.y()) / params_.resolution_m))};
}

Eigen::Vector2d OccupancyGrid::centerOf(int i, int j) const {
  return origin_ + params_.resolution_m * Eigen::Vector2d(i + 0.5, j + 0.5);
}

void OccupancyGrid::add(int i, int j, float v) {
  if (!contains(i, j)) return;
  float& c = cells_[j * width_ + i];
  c = std::clamp(c + v, static_cast<float>(params_.min_log_odds), static_cast<float>(params_.max_log_odds));
}

void OccupancyGrid::insertScan(const Pose2& base, const LaserScan& scan, double free_range_m) {
  const Eigen::Vector2d origin = transformPoint(base, {scan.mount_forward_m, 0});
  const Eigen::Vector2i o = cellOf(origin);
  for (size_t k = 0; k < scan.ranges_m.size(); ++k) {
    const double r = scan.ranges_m[k];
    const bool hit = std::isfinite(r) && r <= scan.max_range_m && r > 0.05;
    const double len = hit ? r : std::min(free_range_m, scan.max_range_m);
    const double a = base.theta_rad + scan.angle_min_rad + static_cast<double>(k) * scan.angle_increment_rad;
    const Eigen::Vector2d end = origin + len * Eigen::Vector2d(std::cos(a), std::sin(a));
    const Eigen::Vector2i e = cellOf(end);
    // Bresenham from the scanner's cell to the end cell; the end cell itself is the hit.
    int x = o.x(), y = o.y();
    const int dx = std::abs(e.x() - x), dy = -std::abs(e.y() - y);
    const int sx = x < e.x() ? 1 : -1, sy = y < e.y() ? 1 : -1;
    int err = dx + dy;
    // The last cells before a hit are not cleared: a beam grazing a wall passes through the
    // wall's own cells next to its endpoint, and clearing them would erase walls seen at a slant.
    const int keep = hit ? 2 : 0;
    while (!(x == e.x() && y == e.y())) {
      if (std::max(std::abs(e.x() - x), std::abs(e.y() - y)) > keep)
        add(x, y, static_cast<float>(params_.miss_log_odds));
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x += sx;
      if (e2 <= dx) err += dx, y += sy;
    }
    add(e.x(), e.y(), static_cast<float>(hit ? params_.hit_log_odds : params_.miss_log_odds));
  }
}

OccupancyGrid OccupancyGrid::cropped(int margin) const {
  int x0 = width_, y0 = height_, x1 = -1, y1 = -1;
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i)
      if (cells_[j * width_ + i] != 0.f) x0 = std::min(x0, i), x1 = std::max(x1, i), y0 = std::min(y0, j), y1 = std::max(y1, j);
  if (x1 < 0) return *this;
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(width_ - 1, x1 + margin), y1 = std::min(height_ - 1, y1 + margin);
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<float> c(static_cast<size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) c[j * w + i] = cells_[(j + y0) * width_ + (i + x0)];
  return OccupancyGrid(origin_ + params_.resolution_m * Eigen::Vector2d(x0, y0), w, h, std::move(c), params_);
}

LikelihoodField::LikelihoodField(const OccupancyGrid& grid, double sigma_m)
    : origin_(grid.origin_m()), resolution_(grid.resolution_m()), width_(grid.width()),
      height_(grid.height()) {
  if (!(sigma_m > 0)) throw Error("likelihood field: sigma_m must be > 0");
  // distanceTransform measures to the nearest zero pixel: occupied cells are the zeros.
  cv::Mat free(height_, width_, CV_8U);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) free.at<uint8_t>(j, i) = grid.occupied(i, j) ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  values_.resize(static_cast<size_t>(width_) * height_);
  known_.assign(values_.size(), 0);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i)
      if (grid.logOdds(i, j) != 0.f)
        for (int b = std::max(0, j - 2); b <= std::min(height_ - 1, j + 2); ++b)
          for (int a = std::max(0, i - 2); a <= std::min(width_ - 1, i + 2); ++a) known_[b * width_ + a] = 1;
  const double k = resolution_ * resolution_ / (2 * sigma_m * sigma_m);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) {
      const double d = dist.at<float>(j, i);
      values_[j * width_ + i] = static_cast<float>(std::exp(-d * d * k));
    }
}

float LikelihoodField::at(const Eigen::Vector2d& p) const {
  return cell(static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_)),
              static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_)));
}

double LikelihoodField::interpolated(const Eigen::Vector2d& p) const {
  const double fx = (p.x() - origin_.x()) / resolution_ - 0.5;
  const double fy = (p.y() - origin_.y()) / resolution_ - 0.5;
  const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
  const double ax = fx - i, ay = fy - j;
  return (1 - ax) * (1 - ay) * cell(i, j) + ax * (1 - ay) * cell(i + 1, j) +
         (1 - ax) * ay * cell(i, j + 1) + ax * ay * cell(i + 1, j + 1);
}

}  // namespace apprentice::mapping
