#include "sim/home/floor_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::sim::home {
namespace {

using Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();

double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}
std::string at(const Vector2d& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }

Vector2d vec(const apprentice::home::Point2& p) { return {p.x_m(), p.y_m()}; }

// Distance from p to the segment a-b.
double segmentDistance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Ray o + t d (|d| = 1) against segment a-b: the t of the crossing, or +inf.
double raySegment(const Vector2d& o, const Vector2d& d, const Vector2d& a, const Vector2d& b) {
  const Vector2d e = b - a;
  const double denom = cross(d, e);
  if (std::abs(denom) < 1e-15) return kInf;
  const Vector2d ao = a - o;
  const double t = cross(ao, e) / denom;
  const double u = cross(ao, d) / denom;
  if (t < 0 || u < 0 || u > 1) return kInf;
  return t;
}

bool insideConvex(const std::vector<Vector2d>& c, const Vector2d& p) {
  for (size_t i = 0; i < c.size(); ++i)
    if (cross(c[(i + 1) % c.size()] - c[i], p - c[i]) < 0) return false;
  return true;
}

bool insidePolygon(const std::vector<Vector2d>& c, const Vector2d& p) {
  bool in = false;  // even-odd rule
  for (size_t i = 0, j = c.size() - 1; i < c.size(); j = i++) {
    if ((c[i].y() > p.y()) != (c[j].y() > p.y())) {
      const double x = c[j].x() + (p.y() - c[j].y()) * (c[i].x() - c[j].x()) / (c[i].y() - c[j].y());
      if (p.x() < x) in = !in;
    }
  }
  return in;
}

// A rectangle centred at c, half sizes hx along u and hy along the normal of u, counter-clockwise.
std::vector<Vector2d> rectangle(const Vector2d& c, const Vector2d& u, double hx, double hy) {
  const Vector2d n(-u.y(), u.x());
  return {c - hx * u - hy * n, c + hx * u - hy * n, c + hx * u + hy * n, c - hx * u + hy * n};
}

}  // namespace

double wrapToPi_rad(double a) { return std::atan2(std::sin(a), std::cos(a)); }

FloorPlan::FloorPlan(const apprentice::home::Home& description) : description_(description) {
  const std::string home = "home '" + description_.id() + "': ";
  if (description_.id().empty()) throw Error("home: id is empty (every home needs an id)");
  auto finite = [&](const apprentice::home::Point2& p, const std::string& field) {
    if (!std::isfinite(p.x_m()) || !std::isfinite(p.y_m()))
      throw Error(home + field + " is not finite " + at(vec(p)));
  };
  auto positive = [&](double v, const std::string& field) {
    if (!(v > 0) || !std::isfinite(v))
      throw Error(home + field + " is " + fmt(v) + " (must be > 0)");
  };
  for (int i = 0; i < description_.walls_size(); ++i) {
    const auto& w = description_.walls(i);
    const std::string f = "walls[" + std::to_string(i) + "]";
    if (!w.has_start() || !w.has_end()) throw Error(home + f + " needs a start and an end");
    finite(w.start(), f + ".start");
    finite(w.end(), f + ".end");
    positive(w.thickness_m(), f + ".thickness_m");
    const Vector2d a = vec(w.start()), b = vec(w.end());
    if ((b - a).norm() < 1e-6) throw Error(home + f + " has zero length at " + at(a));
    polygons_.push_back({rectangle((a + b) / 2, (b - a).normalized(), (b - a).norm() / 2,
                                   w.thickness_m() / 2),
                         "wall " + std::to_string(i)});
  }
  for (int i = 0; i < description_.furniture_size(); ++i) {
    const auto& fu = description_.furniture(i);
    const std::string f = "furniture[" + std::to_string(i) + "]";
    const std::string what = "furniture '" + fu.name() + "'";
    if (fu.has_box()) {
      const auto& b = fu.box();
      finite(b.center(), f + ".box.center");
      positive(b.length_m(), f + ".box.length_m");
      positive(b.width_m(), f + ".box.width_m");
      polygons_.push_back({rectangle(vec(b.center()),
                                     Vector2d(std::cos(b.yaw_rad()), std::sin(b.yaw_rad())),
                                     b.length_m() / 2, b.width_m() / 2),
                           what});
    } else if (fu.has_circle()) {
      finite(fu.circle().center(), f + ".circle.center");
      positive(fu.circle().radius_m(), f + ".circle.radius_m");
      discs_.push_back({vec(fu.circle().center()), fu.circle().radius_m(), what});
    } else {
      throw Error(home + f + " ('" + fu.name() + "') has no shape (a box or a circle)");
    }
  }
  std::set<std::string> names;
  for (int i = 0; i < description_.rooms_size(); ++i) {
    const auto& r = description_.rooms(i);
    const std::string f = "rooms[" + std::to_string(i) + "]";
    if (r.name().empty()) throw Error(home + f + ".name is empty");
    if (!names.insert(r.name()).second)
      throw Error(home + f + ".name '" + r.name() + "' is given twice");
    if (r.outline_size() < 3)
      throw Error(home + f + " ('" + r.name() + "').outline has " +
                  std::to_string(r.outline_size()) + " corners (needs at least 3)");
    std::vector<Vector2d> outline;
    for (int k = 0; k < r.outline_size(); ++k) {
      finite(r.outline(k), f + ".outline[" + std::to_string(k) + "]");
      outline.push_back(vec(r.outline(k)));
    }
    room_outlines_.push_back(outline);
  }
  if (names.empty()) throw Error(home + "rooms is empty (a home needs at least one room)");
  validate();
}

void FloorPlan::validate() const {
  const std::string home = "home '" + description_.id() + "': ";
  auto known = [&](const std::string& name, const std::string& field) {
    for (const auto& r : description_.rooms())
      if (r.name() == name) return;
    std::string list;
    for (const auto& r : description_.rooms()) list += (list.empty() ? "" : ", ") + r.name();
    throw Error(home + field + " names room '" + name + "', which is not one of the rooms (" +
                list + ")");
  };
  // Rooms must not overlap: no corner of one strictly inside another.
  for (size_t i = 0; i < room_outlines_.size(); ++i)
    for (size_t j = 0; j < room_outlines_.size(); ++j) {
      if (i == j) continue;
      for (const auto& c : room_outlines_[i]) {
        // Shrink towards the room's centroid so shared walls do not count as overlap.
        Vector2d centroid = Vector2d::Zero();
        for (const auto& k : room_outlines_[i]) centroid += k;
        centroid /= static_cast<double>(room_outlines_[i].size());
        const Vector2d probe = c + 0.02 * (centroid - c).normalized();
        if (insidePolygon(room_outlines_[j], probe))
          throw Error(home + "rooms '" + description_.rooms(static_cast<int>(i)).name() + "' and '" +
                      description_.rooms(static_cast<int>(j)).name() + "' overlap at " + at(c));
      }
    }
  for (int i = 0; i < description_.doors_size(); ++i) {
    const auto& d = description_.doors(i);
    const std::string f = "doors[" + std::to_string(i) + "]";
    if (!d.has_center()) throw Error(home + f + " needs a center");
    const Vector2d c = vec(d.center());
    if (!std::isfinite(c.x()) || !std::isfinite(c.y()))
      throw Error(home + f + ".center is not finite");
    if (!(d.width_m() > 0)) throw Error(home + f + ".width_m is " + fmt(d.width_m()) + " (must be > 0)");
    known(d.room_a(), f + ".room_a");
    known(d.room_b(), f + ".room_b");
    if (d.room_a() == d.room_b())
      throw Error(home + f + " joins room '" + d.room_a() + "' to itself");
    // The gap is really there: the door's centre is at least half its width from every wall.
    const double gap = 2 * clearance_m(c);
    if (gap < d.width_m() - 0.02)
      throw Error(home + f + " (" + d.room_a() + " - " + d.room_b() + ") at " + at(c) +
                  ": the gap is only " + fmt(gap) + " m wide, not " + fmt(d.width_m()) +
                  " m (" + nearestObstacle(c) + " is in it)");
  }
  const auto& s = description_.robot_start();
  const Vector2d start(s.x_m(), s.y_m());
  if (!std::isfinite(s.x_m()) || !std::isfinite(s.y_m()) || !std::isfinite(s.theta_rad()))
    throw Error(home + "robot_start is not finite");
  if (roomAt(start).empty()) throw Error(home + "robot_start " + at(start) + " is in no room");
  if (clearance_m(start) <= 0)
    throw Error(home + "robot_start " + at(start) + " is inside " + nearestObstacle(start));
  std::set<std::string> routes;
  for (int i = 0; i < description_.routes_size(); ++i) {
    const auto& r = description_.routes(i);
    const std::string f = "routes[" + std::to_string(i) + "] ('" + r.name() + "')";
    if (r.name().empty()) throw Error(home + "routes[" + std::to_string(i) + "].name is empty");
    if (!routes.insert(r.name()).second) throw Error(home + f + ": the name is given twice");
    if (r.waypoints_size() < 2) throw Error(home + f + " has fewer than 2 waypoints");
    for (int k = 0; k < r.waypoints_size(); ++k) {
      const auto& w = r.waypoints(k);
      const std::string wf = f + ".waypoints[" + std::to_string(k) + "]";
      const Vector2d p = vec(w.position());
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) throw Error(home + wf + " is not finite");
      if (!w.room().empty()) {
        known(w.room(), wf + ".room");
        if (roomAt(p) != w.room())
          throw Error(home + wf + " names room '" + w.room() + "' at " + at(p) + ", which is in " +
                      (roomAt(p).empty() ? std::string("no room") : "'" + roomAt(p) + "'"));
      }
      if (w.door()) {
        bool near = false;
        for (const auto& d : description_.doors())
          near = near || (vec(d.center()) - p).norm() <= std::max(0.3, d.width_m() / 2);
        if (!near) throw Error(home + wf + " says 'door' at " + at(p) + ", where there is no door");
      }
      if (k == 0) continue;
      // The leg must keep the person's clearance from every obstacle: never through a wall.
      const Vector2d a = vec(r.waypoints(k - 1).position());
      const int steps = std::max(1, static_cast<int>(std::ceil((p - a).norm() / 0.02)));
      for (int j = 0; j <= steps; ++j) {
        const Vector2d q = a + (p - a) * (static_cast<double>(j) / steps);
        if (clearance_m(q) < kPersonClearance_m)
          throw Error(home + f + " leg " + std::to_string(k - 1) + " -> " + std::to_string(k) +
                      " passes through " + nearestObstacle(q) + " at " + at(q) +
                      " (a person needs " + fmt(kPersonClearance_m) + " m)");
      }
    }
  }
}

double FloorPlan::castRay_m(const Vector2d& origin, double angle_rad, double max_range_m) const {
  const Vector2d d(std::cos(angle_rad), std::sin(angle_rad));
  double best = kInf;
  for (const auto& poly : polygons_) {
    if (insideConvex(poly.corners, origin)) return 0;
    const auto& c = poly.corners;
    for (size_t i = 0; i < c.size(); ++i)
      best = std::min(best, raySegment(origin, d, c[i], c[(i + 1) % c.size()]));
  }
  for (const auto& disc : discs_) {
    const Vector2d oc = origin - disc.center;
    const double b = oc.dot(d);
    const double cc = oc.squaredNorm() - disc.radius_m * disc.radius_m;
    if (cc <= 0) return 0;
    const double disc2 = b * b - cc;
    if (disc2 < 0) continue;
    const double t = -b - std::sqrt(disc2);
    if (t >= 0) best = std::min(best, t);
  }
  return best <= max_range_m ? best : kInf;
}

double FloorPlan::clearance_m(const Vector2d& p) const {
  double best = kInf;
  for (const auto& poly : polygons_) {
    if (insideConvex(poly.corners, p)) return 0;
    const auto& c = poly.corners;
    for (size_t i = 0; i < c.size(); ++i)
      best = std::min(best, segmentDistance(p, c[i], c[(i + 1) % c.size()]));
  }
  for (const auto& disc : discs_) best = std::min(best, std::max(0.0, (p - disc.center).norm() - disc.radius_m));
  return best;
}

std::string FloorPlan::nearestObstacle(const Vector2d& p) const {
  double best = kInf;
  std::string what = "nothing";
  for (const auto& poly : polygons_) {
    const auto& c = poly.corners;
    double d = insideConvex(c, p) ? 0 : kInf;
    for (size_t i = 0; i < c.size(); ++i) d = std::min(d, segmentDistance(p, c[i], c[(i + 1) % c.size()]));
    if (d < best) best = d, what = poly.what;
  }
  for (const auto& disc : discs_) {
    const double d = std::max(0.0, (p - disc.center).norm() - disc.radius_m);
    if (d < best) best = d, what = disc.what;
  }
  return what;
}

std::string FloorPlan::roomAt(const Vector2d& p) const {
  for (size_t i = 0; i < room_outlines_.size(); ++i)
    if (insidePolygon(room_outlines_[i], p)) return description_.rooms(static_cast<int>(i)).name();
  return "";
}

std::vector<std::string> FloorPlan::roomNames() const {
  std::vector<std::string> out;
  for (const auto& r : description_.rooms()) out.push_back(r.name());
  return out;
}

const apprentice::home::Route& FloorPlan::route(const std::string& name) const {
  std::string list;
  for (const auto& r : description_.routes()) {
    if (r.name() == name) return r;
    list += (list.empty() ? "" : ", ") + r.name();
  }
  throw Error("home '" + id() + "': unknown route '" + name + "' (the home's routes: " + list + ")");
}

FloorPlan loadHome(const std::string& path) {
  apprentice::home::Home h;
  readJsonFile(path, h);
  try {
    return FloorPlan(h);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace apprentice::sim::home
