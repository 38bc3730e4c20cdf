#include "host/mapping/person_following.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "host/mapping/laser_scan.h"

namespace apprentice::mapping {

Eigen::Vector2d personPosition(const Pose2& robot, const PersonSighting& s) {
  return transformPoint(robot, {s.range_m * std::cos(s.bearing_rad), s.range_m * std::sin(s.bearing_rad)});
}

PersonFollower::PersonFollower(const FollowParams& params) : params_(params) {
  if (!(params.follow_distance_m > 0) || !(params.lookahead_m > 0) || !(params.max_speed_mps > 0) ||
      !(params.crumb_spacing_m > 0) || !(params.reached_m > 0))
    throw Error("person follower: distances and speeds must be > 0");
}

BaseCommand PersonFollower::update(const Pose2& robot, const PersonSighting& s, double dt_s) {
  const Eigen::Vector2d here = robot.position_m();
  if (s.seen) {
    // Smooth the detector's noise, so that a person standing still lays no zig-zag of points.
    const Eigen::Vector2d seen = personPosition(robot, s);
    smoothed_ = (!has_smoothed_ || (seen - smoothed_).norm() > 0.5) ? seen
                                                                     : smoothed_ + 0.3 * (seen - smoothed_);
    has_smoothed_ = true;
    if (crumbs_.empty() || (smoothed_ - crumbs_.back()).norm() >= params_.crumb_spacing_m) {
      if (!crumbs_.empty()) walked_since_ += (smoothed_ - crumbs_.back()).norm();
      crumbs_.push_back(smoothed_);
    }
  }
  // The person's speed along their path, over half-second windows, fed forward so that the
  // distance kept does not grow with the walking speed.
  time_since_ += std::max(0.0, dt_s);
  if (time_since_ >= 0.5) {
    person_speed_mps_ = 0.5 * person_speed_mps_ + 0.5 * walked_since_ / time_since_;
    walked_since_ = time_since_ = 0;
  }
  // Path points up to the nearest one the robot has reached are behind it (keep the last: it is
  // the person). The nearest, not the first: a path that comes back past the robot is cut short.
  size_t reached = crumbs_.size();
  double nearest = params_.reached_m;
  for (size_t i = 0; i + 1 < crumbs_.size(); ++i) {
    const double d = (crumbs_[i] - here).norm();
    if (d < nearest) nearest = d, reached = i;
  }
  if (reached < crumbs_.size()) crumbs_.erase(crumbs_.begin(), crumbs_.begin() + static_cast<long>(reached) + 1);
  path_length_m_ = 0;
  if (crumbs_.empty()) return {};
  path_length_m_ = (crumbs_.front() - here).norm();
  for (size_t i = 1; i < crumbs_.size(); ++i) path_length_m_ += (crumbs_[i] - crumbs_[i - 1]).norm();
  // Pure pursuit: the first path point at least the look-ahead away.
  Eigen::Vector2d target = crumbs_.back();
  for (const auto& c : crumbs_)
    if ((c - here).norm() >= params_.lookahead_m) {
      target = c;
      break;
    }
  target_ = target;
  const Eigen::Vector2d d = target - here;
  const double alpha = wrapToPi_rad(std::atan2(d.y(), d.x()) - robot.theta_rad);
  BaseCommand cmd;
  cmd.turn_rate_radps = std::clamp(params_.turn_gain * alpha, -params_.max_turn_rate_radps,
                                   params_.max_turn_rate_radps);
  // Lost from sight (round a corner): go on to where the person was last seen.
  const double excess = path_length_m_ - (s.seen ? params_.follow_distance_m : 0.0);
  if (!s.seen && crumbs_.size() == 1 && (crumbs_.front() - here).norm() < params_.reached_m) return {};
  if (excess <= 0) {
    // Close enough: stop, but keep facing the person.
    const Eigen::Vector2d p = crumbs_.back() - here;
    const double to_person = wrapToPi_rad(std::atan2(p.y(), p.x()) - robot.theta_rad);
    cmd.turn_rate_radps = std::abs(to_person) > 0.3
        ? std::clamp(params_.turn_gain * to_person, -params_.max_turn_rate_radps, params_.max_turn_rate_radps)
        : 0.0;
    return cmd;
  }
  if (std::abs(alpha) < params_.turn_in_place_rad)
    cmd.speed_mps = std::min(params_.max_speed_mps, (s.seen ? person_speed_mps_ : 0.0) + params_.speed_gain * excess) *
                    std::cos(alpha);
  return cmd;
}

TourRecorder::TourRecorder(double pass_radius_m) : pass_radius_m_(pass_radius_m) {
  if (!(pass_radius_m > 0)) throw Error("tour recorder: pass_radius_m must be > 0");
}

void TourRecorder::saw(const Pose2& robot, const PersonSighting& s) {
  if (!s.seen) return;
  seen_ever_ = true;
  last_seen_ = personPosition(robot, s);
}

void TourRecorder::heard(bool door, const std::string& room, const Pose2& robot, const PersonSighting& s) {
  saw(robot, s);
  const Eigen::Vector2d at = s.seen ? personPosition(robot, s) : seen_ever_ ? last_seen_ : robot.position_m();
  last_anchor_ = at;
  pending_.push_back({door, room, at, std::numeric_limits<double>::infinity()});
}

void TourRecorder::addPose(const Pose2& robot) {
  TrajectorySample sample;
  sample.pose = robot;
  // Remarks are attached in the order they were said, at most one door per sample.
  while (!pending_.empty()) {
    Remark& r = pending_.front();
    const double d = (r.at - robot.position_m()).norm();
    const bool passed = (r.closest_m <= pass_radius_m_ && d > r.closest_m + 0.03) || d < 0.05;
    r.closest_m = std::min(r.closest_m, d);
    if (!passed) break;
    if (r.door) {
      if (sample.door) break;
      sample.door = true;
    } else {
      if (!sample.room_label.empty()) break;
      sample.room_label = r.room;
    }
    pending_.pop_front();
  }
  samples_.push_back(sample);
}

}  // namespace apprentice::mapping
