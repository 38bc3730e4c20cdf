#include "sim/home/walking_person.h"

#include <cmath>

#include "common/error.h"

namespace apprentice::sim::home {
namespace {
Eigen::Vector2d at(const apprentice::home::Waypoint& w) {
  return {w.position().x_m(), w.position().y_m()};
}
}  // namespace

WalkingPerson::WalkingPerson(const apprentice::home::Route& route, const PersonParams& params)
    : route_(route), params_(params) {
  if (route.waypoints_size() < 2) throw Error("person: route '" + route.name() + "' has fewer than 2 waypoints");
  if (!(params.walking_speed_mps > 0)) throw Error("person: walking_speed_mps must be > 0");
  if (!(params.resume_distance_m > 0) || params.resume_distance_m > params.wait_distance_m)
    throw Error("person: resume_distance_m must be in (0, wait_distance_m]");
  position_ = at(route.waypoints(0));
}

std::vector<Utterance> WalkingPerson::arrive(int k) {
  std::vector<Utterance> out;
  const auto& w = route_.waypoints(k);
  if (w.door()) out.push_back({time_s_, true, "", position_});
  if (!w.room().empty()) out.push_back({time_s_, false, w.room(), position_});
  return out;
}

std::vector<Utterance> WalkingPerson::step(double dt_s, const Eigen::Vector2d& robot) {
  std::vector<Utterance> said;
  if (!said_first_) {
    said_first_ = true;
    said = arrive(0);
  }
  time_s_ += dt_s;
  if (done()) return said;
  const double gap = (robot - position_).norm();
  if (waiting_ && gap <= params_.resume_distance_m) waiting_ = false;
  if (!waiting_ && gap > params_.wait_distance_m) waiting_ = true;
  if (waiting_) return said;
  double left = params_.walking_speed_mps * dt_s;
  while (left > 0 && !done()) {
    const Eigen::Vector2d target = at(route_.waypoints(next_));
    const double d = (target - position_).norm();
    if (d <= left) {
      position_ = target;
      walked_m_ += d;
      left -= d;
      auto u = arrive(next_);
      said.insert(said.end(), u.begin(), u.end());
      ++next_;
    } else {
      position_ += (target - position_) * (left / d);
      walked_m_ += left;
      left = 0;
    }
  }
  return said;
}

PersonTracker::PersonTracker(const FloorPlan& plan, const Params& params, uint64_t seed)
    : plan_(plan), params_(params), rng_(seed) {}

PersonSighting PersonTracker::sight(const Pose2& base, const Eigen::Vector2d& person) {
  PersonSighting s;
  const Eigen::Vector2d d = person - base.position_m();
  const double range = d.norm();
  if (range > params_.max_range_m || range < 1e-6) return s;
  const double angle = std::atan2(d.y(), d.x());
  // Hidden behind a wall or furniture?
  if (plan_.castRay_m(base.position_m(), angle, range) < range - 0.2) return s;
  s.seen = true;
  s.range_m = range + params_.range_sigma_m * unit_(rng_);
  s.bearing_rad = wrapToPi_rad(angle - base.theta_rad + params_.bearing_sigma_rad * unit_(rng_));
  return s;
}

}  // namespace apprentice::sim::home
