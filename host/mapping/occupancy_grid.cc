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
  hit_n_.assign(cells_.size(), 0.f);
  hit_dx_.assign(cells_.size(), 0.f);
  hit_dy_.assign(cells_.size(), 0.f);
}

OccupancyGrid::OccupancyGrid(const Eigen::Vector2d& origin, int width, int height,
                             std::vector<float> log_odds, const GridParams& params)
    : params_(params), origin_(origin), width_(width), height_(height), cells_(std::move(log_odds)) {
  if (!(params.resolution_m > 0)) throw Error("occupancy grid: resolution_m must be > 0");
  if (width <= 0 || height <= 0 || cells_.size() != static_cast<size_t>(width) * height)
    throw Error("occupancy grid: " + std::to_string(cells_.size()) + " cells for " +
                std::to_string(width) + " x " + std::to_string(height));
  hit_n_.assign(cells_.size(), 0.f);
  hit_dx_.assign(cells_.size(), 0.f);
  hit_dy_.assign(cells_.size(), 0.f);
}

void OccupancyGrid::setHits(std::vector<float> n, std::vector<float> dx, std::vector<float> dy) {
  if (n.size() != cells_.size() || dx.size() != cells_.size() || dy.size() != cells_.size())
    throw Error("occupancy grid: hits for " + std::to_string(n.size()) + " cells, the grid has " +
                std::to_string(cells_.size()));
  hit_n_ = std::move(n);
  hit_dx_ = std::move(dx);
  hit_dy_ = std::move(dy);
}

Eigen::Vector2d OccupancyGrid::hitMean(int i, int j) const {
  const Eigen::Vector2d c = centerOf(i, j);
  if (!contains(i, j)) return c;
  const size_t k = static_cast<size_t>(j) * width_ + i;
  if (hit_n_[k] <= 0) return c;
  return c + Eigen::Vector2d(hit_dx_[k], hit_dy_[k]) / hit_n_[k];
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
    if (std::isnan(r)) continue;  // no reading (e.g. the person, masked out)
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
    if (hit && contains(e.x(), e.y())) {
      // The mean of the hits, over the latest 50 or so (older ones fade, so a moved thing moves).
      const size_t c = static_cast<size_t>(e.y()) * width_ + e.x();
      const Eigen::Vector2d off = end - centerOf(e.x(), e.y());
      if (hit_n_[c] >= 50) {
        const float keep = 49.f / 50.f;
        hit_n_[c] *= keep, hit_dx_[c] *= keep, hit_dy_[c] *= keep;
      }
      hit_n_[c] += 1;
      hit_dx_[c] += static_cast<float>(off.x());
      hit_dy_[c] += static_cast<float>(off.y());
    }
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
  std::vector<float> c(static_cast<size_t>(w) * h), n(c.size()), dx(c.size()), dy(c.size());
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const size_t from = static_cast<size_t>(j + y0) * width_ + (i + x0), to = static_cast<size_t>(j) * w + i;
      c[to] = cells_[from], n[to] = hit_n_[from], dx[to] = hit_dx_[from], dy[to] = hit_dy_[from];
    }
  OccupancyGrid out(origin_ + params_.resolution_m * Eigen::Vector2d(x0, y0), w, h, std::move(c), params_);
  out.setHits(std::move(n), std::move(dx), std::move(dy));
  return out;
}

LikelihoodField::LikelihoodField(const OccupancyGrid& grid, double sigma_m)
    : origin_(grid.origin_m()), resolution_(grid.resolution_m()), width_(grid.width()),
      height_(grid.height()) {
  if (!(sigma_m > 0)) throw Error("likelihood field: sigma_m must be > 0");
  inv_two_sigma2_ = 1 / (2 * sigma_m * sigma_m);
  const size_t n = static_cast<size_t>(width_) * height_;
  nearest_x_.assign(n, 0.f);
  nearest_y_.assign(n, 0.f);
  near_.assign(n, 0);
  known_.assign(n, 0);
  // distanceTransform measures to the nearest zero pixel: occupied cells are the zeros. With
  // DIST_LABEL_PIXEL every zero pixel has its own label, which says which one is nearest.
  cv::Mat free(height_, width_, CV_8U);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) free.at<uint8_t>(j, i) = grid.occupied(i, j) ? 0 : 255;
  cv::Mat dist, labels;
  cv::distanceTransform(free, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<Eigen::Vector2d> mean_of_label(1, Eigen::Vector2d::Zero());
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i)
      if (free.at<uint8_t>(j, i) == 0) {
        const int label = labels.at<int>(j, i);
        if (label >= static_cast<int>(mean_of_label.size())) mean_of_label.resize(label + 1, Eigen::Vector2d::Zero());
        mean_of_label[label] = grid.hitMean(i, j);
      }
  const double reach_cells = 4 * sigma_m / resolution_ + 1.5;
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) {
      const size_t k = static_cast<size_t>(j) * width_ + i;
      const int label = labels.at<int>(j, i);
      if (label > 0 && label < static_cast<int>(mean_of_label.size()) && dist.at<float>(j, i) <= reach_cells) {
        near_[k] = 1;
        nearest_x_[k] = static_cast<float>(mean_of_label[label].x());
        nearest_y_[k] = static_cast<float>(mean_of_label[label].y());
      }
    }
  // Known: seen cells grown by two cells.
  cv::Mat seen(height_, width_, CV_8U);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) seen.at<uint8_t>(j, i) = grid.logOdds(i, j) != 0.f ? 1 : 0;
  cv::Mat grown;
  cv::dilate(seen, grown, cv::Mat::ones(5, 5, CV_8U));
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i) known_[static_cast<size_t>(j) * width_ + i] = grown.at<uint8_t>(j, i);
}

}  // namespace apprentice::mapping
