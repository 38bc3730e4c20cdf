#include "host/mapping/laser_slam.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace apprentice::mapping {

LaserSlam::LaserSlam(const SlamParams& params)
    : params_(params), grid_(Eigen::Vector2d::Zero(), params.grid_size_m, params.grid) {
  if (params.beam_stride < 1 || params.field_refresh_inserts < 1)
    throw Error("slam: beam_stride and field_refresh_inserts must be >= 1");
}

const Pose2& LaserSlam::addScan(const Pose2& odom, const LaserScan& scan) {
  ++scans_;
  odometry_.push_back(odom);
  scans_kept_.push_back(scan);
  if (!started_) {
    started_ = true;
    last_odom_ = odom;
    pose_ = {};
    grid_.insertScan(pose_, scan);
    field_ = LikelihoodField(grid_, params_.field_sigma_m);
    last_insert_ = pose_;
    trajectory_.push_back(pose_);
    return pose_;
  }
  // Predict with the odometry increment, then correct against the map so far.
  const Pose2 predicted = compose(pose_, between(last_odom_, odom));
  last_odom_ = odom;
  // Endpoints where the map so far has not been seen would pull the pose back towards the
  // mapped part (they score nothing wherever they land): leave them out.
  auto points = scanEndpoints(scan, params_.beam_stride);
  points.erase(std::remove_if(points.begin(), points.end(),
                              [&](const Eigen::Vector2d& p) { return !field_.known(transformPoint(predicted, p)); }),
               points.end());
  const MatchResult m = matchScan(field_, points, predicted, params_.match);
  last_score_ = m.score;
  if (m.score >= params_.min_match_score && m.points >= 10) {
    pose_ = m.pose;
  } else {
    pose_ = predicted;
    ++rejected_;
  }
  trajectory_.push_back(pose_);
  const Pose2 moved = between(last_insert_, pose_);
  if (std::hypot(moved.x_m, moved.y_m) >= params_.insert_distance_m ||
      std::abs(moved.theta_rad) >= params_.insert_angle_rad) {
    grid_.insertScan(pose_, scan);
    last_insert_ = pose_;
    if (++inserts_since_field_ >= params_.field_refresh_inserts) {
      field_ = LikelihoodField(grid_, params_.field_sigma_m);
      inserts_since_field_ = 0;
    }
  }
  return pose_;
}

std::vector<Pose2> LaserSlam::refine(int passes, const LocalizerParams* lp) {
  const LocalizerParams params = lp ? *lp : LocalizerParams{};
  for (int pass = 0; pass < passes && !scans_kept_.empty(); ++pass) {
    MapLocalizer again(grid_, trajectory_.front(), params);
    std::vector<Pose2> poses;
    poses.reserve(scans_kept_.size());
    for (size_t i = 0; i < scans_kept_.size(); ++i) poses.push_back(again.update(odometry_[i], scans_kept_[i]));
    // The same map from the new poses, entered by the same rule as while mapping.
    grid_ = OccupancyGrid(Eigen::Vector2d::Zero(), params_.grid_size_m, params_.grid);
    Pose2 last = poses.front();
    grid_.insertScan(last, scans_kept_.front());
    for (size_t i = 1; i < poses.size(); ++i) {
      const Pose2 moved = between(last, poses[i]);
      if (std::hypot(moved.x_m, moved.y_m) >= params_.insert_distance_m ||
          std::abs(moved.theta_rad) >= params_.insert_angle_rad) {
        grid_.insertScan(poses[i], scans_kept_[i]);
        last = poses[i];
      }
    }
    trajectory_ = poses;
  }
  field_ = LikelihoodField(grid_, params_.field_sigma_m);
  pose_ = trajectory_.back();
  return trajectory_;
}

MapLocalizer::MapLocalizer(const OccupancyGrid& map, const Pose2& initial, const LocalizerParams& params)
    : params_(params), pose_(initial) {
  if (map.width() == 0 || map.height() == 0) throw Error("localizer: the map's grid is empty");
  if (params.beam_stride < 1) throw Error("localizer: beam_stride must be >= 1");
  field_ = LikelihoodField(map, params.field_sigma_m);
}

double MapLocalizer::initialize(const Pose2& hint, const Pose2& odom, const LaserScan& scan) {
  MatchParams wide = params_.match;
  wide.window_xy_m = params_.init_window_xy_m;
  wide.window_theta_rad = params_.init_window_theta_rad;
  wide.step_theta_rad = 0.0175;
  wide.prior_weight = 0;
  const auto points = scanEndpoints(scan, std::max(params_.beam_stride, 4));
  MatchResult m = matchScan(field_, points, hint, wide);
  // Then the normal fine match from there, with all the tracking's points.
  m = matchScan(field_, scanEndpoints(scan, params_.beam_stride), m.pose, params_.match);
  pose_ = m.pose;
  last_odom_ = odom;
  started_ = true;
  last_score_ = m.score;
  return m.score;
}

const Pose2& MapLocalizer::update(const Pose2& odom, const LaserScan& scan) {
  if (!started_) {
    started_ = true;
    last_odom_ = odom;
  }
  const Pose2 predicted = compose(pose_, between(last_odom_, odom));
  last_odom_ = odom;
  const MatchResult m = matchScan(field_, scanEndpoints(scan, params_.beam_stride), predicted, params_.match);
  last_score_ = m.score;
  if (m.score >= params_.min_match_score && m.points >= 10) {
    pose_ = m.pose;
    // Limit the correction one scan may make.
    const Eigen::Vector2d d = pose_.position_m() - predicted.position_m();
    if (params_.max_correction_m > 0 && d.norm() > params_.max_correction_m) {
      const Eigen::Vector2d p = predicted.position_m() + d * (params_.max_correction_m / d.norm());
      pose_.x_m = p.x();
      pose_.y_m = p.y();
    }
    const double dth = wrapToPi_rad(pose_.theta_rad - predicted.theta_rad);
    if (params_.max_correction_rad > 0 && std::abs(dth) > params_.max_correction_rad)
      pose_.theta_rad = wrapToPi_rad(predicted.theta_rad + std::copysign(params_.max_correction_rad, dth));
  } else {
    pose_ = predicted;
    ++rejected_;
  }
  return pose_;
}

}  // namespace apprentice::mapping
