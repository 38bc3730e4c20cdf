#include "sim/person/demonstrating_person.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include "common/error.h"
#include "sim/person/hand_parts.h"
#include "sim/robot/pose_conversions.h"

namespace apprentice::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPutDownGap_m = 0.0003;  // the object's bottom above the table when released
constexpr double kTableMargin_m = 0.01;   // a target's footprint stays this far inside the edges

double minimumJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

double yawOf(const Eigen::Isometry3d& x) { return std::atan2(x.linear()(1, 0), x.linear()(0, 0)); }

Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// An object's footprint on the table as a convex polygon (a cylinder's as a 16-gon around it).
std::vector<Eigen::Vector2d> footprint(const SceneObject& o, double x, double y, double yaw) {
  std::vector<Eigen::Vector2d> v;
  const Eigen::Rotation2Dd r(yaw);
  if (o.shape() == SceneObject::SHAPE_CYLINDER) {
    const double radius = o.size_m().x() / 2 / std::cos(M_PI / 16);
    for (int k = 0; k < 16; ++k)
      v.emplace_back(x + radius * std::cos(k * M_PI / 8), y + radius * std::sin(k * M_PI / 8));
  } else {
    const double hx = o.size_m().x() / 2, hy = o.size_m().y() / 2;
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(hx, hy), Eigen::Vector2d(-hx, hy), Eigen::Vector2d(-hx, -hy),
                                     Eigen::Vector2d(hx, -hy)})
      v.push_back(Eigen::Vector2d(x, y) + r * c);
  }
  return v;
}

// Separating-axis test of two convex polygons (touching is not overlapping).
bool overlap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  for (const auto* poly : {&a, &b}) {
    for (size_t i = 0; i < poly->size(); ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
      for (const auto& p : a) amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b) bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      if (amax <= bmin + 1e-12 || bmax <= amin + 1e-12) return false;
    }
  }
  return true;
}

int graspIndexOf(const std::string& name) {
  const auto& names = emulatedGraspNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string defaultGrasp(const SceneObject& o) {
  if (o.shape() == SceneObject::SHAPE_CYLINDER) {
    const double d = o.size_m().x();
    return d <= 0.035 ? "small_diameter" : d <= 0.06 ? "medium_wrap" : "large_diameter";
  }
  const double narrow = std::min(o.size_m().x(), o.size_m().y());
  return narrow <= 0.06 ? "three_finger_thumb" : narrow <= 0.08 ? "four_finger_thumb" : "large_diameter";
}

DemonstratingPerson::DemonstratingPerson(const Scene& scene, const std::vector<ObjectPose>& current_poses,
                                         std::vector<ScriptedMove> moves, uint64_t seed, double speed)
    : user_(HumanUser::fromSeed(seed)) {
  if (!std::isfinite(speed) || speed < 0.2 || speed > 5.0)
    throw Error("demonstration: speed " + number(speed) + " is outside 0.2 .. 5");
  if (moves.empty()) throw Error("demonstration: no moves");
  if (moves.size() > 100) throw Error("demonstration: more than 100 moves");

  // Where the person stands: at the table edge farthest from the robot base along x, facing it.
  const Table& table = scene.table();
  const double top_z = table.center_m().z();
  const double x_min = table.center_m().x() - table.size_m().x() / 2, x_max = table.center_m().x() + table.size_m().x() / 2;
  const double y_min = table.center_m().y() - table.size_m().y() / 2, y_max = table.center_m().y() + table.size_m().y() / 2;
  const double facing = std::abs(x_min) >= std::abs(x_max) ? 1.0 : -1.0;  // +1: the person looks along +x
  const double edge_x = facing > 0 ? x_min : x_max;
  const double person_yaw = facing > 0 ? 0.0 : M_PI;
  const Eigen::Matrix3d base_from_person = rotZ(person_yaw);
  const double y_mid = table.center_m().y();
  shoulder_ = Eigen::Vector3d(edge_x - facing * 0.10, y_mid - facing * 0.20, top_z + 0.40);

  // The objects where they stand now; updated move by move as the script moves them.
  struct Belief {
    const SceneObject* object;
    Eigen::Isometry3d pose;
  };
  std::map<std::string, Belief> objects;
  std::string names;
  double tallest = 0;
  for (const SceneObject& o : scene.objects()) {
    objects[o.name()] = Belief{&o, isometryOf(o.pose())};
    names += (names.empty() ? "" : ", ") + o.name();
    tallest = std::max(tallest, o.size_m().z());
  }
  for (const ObjectPose& p : current_poses)
    if (objects.count(p.name())) objects[p.name()].pose = isometryOf(p.pose());

  // Checks every move against the objects where they will be at that move, before planning.
  struct Checked {
    std::string grasp;
    Eigen::Isometry3d from, to;
  };
  std::vector<Checked> checked;
  for (size_t i = 0; i < moves.size(); ++i) {
    const ScriptedMove& m = moves[i];
    const std::string where = "demonstration move " + std::to_string(i + 1) + " (object '" + m.object + "')";
    const auto it = objects.find(m.object);
    if (it == objects.end())
      throw Error("demonstration move " + std::to_string(i + 1) + ": no object named '" + m.object +
                  "' in the scene (it has: " + (names.empty() ? "nothing" : names) + ")");
    if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !std::isfinite(m.theta_deg))
      throw Error(where + ": the target x, y, theta_deg must be finite numbers");
    const SceneObject& o = *it->second.object;
    std::string grasp = m.grasp.empty() ? defaultGrasp(o) : m.grasp;
    if (graspIndexOf(grasp) < 0) {
      std::string all;
      for (const auto& n : emulatedGraspNames()) all += (all.empty() ? "" : ", ") + n;
      throw Error(where + ": unknown grasp type '" + grasp + "' (known: " + all + ")");
    }
    if (grasp == "platform")
      throw Error(where + ": the platform grasp holds an object from below and cannot take it off the table");
    const Eigen::Isometry3d& now = it->second.pose;
    if (now.linear()(2, 2) < std::cos(5 * kDeg))
      throw Error(where + ": the object is not upright; the person only moves upright objects");
    const double yaw = m.theta_deg * kDeg;
    for (const Eigen::Vector2d& v : footprint(o, m.x_m, m.y_m, yaw))
      if (v.x() < x_min + kTableMargin_m || v.x() > x_max - kTableMargin_m || v.y() < y_min + kTableMargin_m ||
          v.y() > y_max - kTableMargin_m)
        throw Error(where + ": target (" + number(m.x_m) + ", " + number(m.y_m) + ") m is off the table");
    const Eigen::Vector3d target_centre(m.x_m, m.y_m, top_z + o.size_m().z() / 2);
    if ((target_centre - shoulder_).norm() > kPersonReach_m)
      throw Error(where + ": target (" + number(m.x_m) + ", " + number(m.y_m) + ") m is out of the person's reach (" +
                  number((target_centre - shoulder_).norm()) + " m from their shoulder, at most " +
                  number(kPersonReach_m) + ")");
    if ((now.translation() - shoulder_).norm() > kPersonReach_m)
      throw Error(where + ": the object at (" + number(now.translation().x()) + ", " + number(now.translation().y()) +
                  ") m is out of the person's reach");
    const auto target_print = footprint(o, m.x_m, m.y_m, yaw);
    for (const auto& [name, other] : objects) {
      if (name == m.object) continue;
      const Eigen::Isometry3d& op = other.pose;
      if (overlap(target_print, footprint(*other.object, op.translation().x(), op.translation().y(), yawOf(op))))
        throw Error(where + ": target (" + number(m.x_m) + ", " + number(m.y_m) + ") m overlaps object '" + name +
                    "' where it stands");
    }
    Eigen::Isometry3d placed = Eigen::Isometry3d::Identity();
    placed.linear() = rotZ(yaw);
    placed.translation() = Eigen::Vector3d(m.x_m, m.y_m, top_z + o.size_m().z() / 2 + kPutDownGap_m);
    checked.push_back(Checked{grasp, now, placed});
    it->second.pose = placed;
  }

  // Plans the motion: the person's timing and style, with a little variation per move.
  std::mt19937_64 rng(seed * 0xA24BAED4963EE407ull + 0x9FB21C651E98DF25ull);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const double md = user_.mean_duration_s;
  const auto jitter = [&] { return (0.9 + 0.2 * u(rng)) / speed; };
  const double relaxed_deg[10] = {30, 20, 20, 15, 3, 25, 30, 3, 30, 35};
  const HandPosture relaxed = fromDegrees(relaxed_deg);
  const Eigen::Vector3d rest_p = Eigen::Vector3d(edge_x + facing * 0.18, y_mid - facing * 0.22, top_z + 0.06) +
                                 Eigen::Vector3d(user_.start_offset_m.x(), user_.start_offset_m.y(),
                                                 std::max(0.0, user_.start_offset_m.z())) * 0.5;
  const GraspPlacement palm_down = graspPlacement(graspIndexOf("power_sphere"), user_.hand_scale, 0.07);
  const Eigen::Quaterniond rest_q(base_from_person * rotZ(-30 * kDeg) * palm_down.hand_axes);
  const Key rest{rest_p, rest_q, relaxed};

  double t = 0;
  Key at = rest;
  const auto go = [&](const Key& to, double duration) {
    segments_.push_back(Segment{t, t + duration, at, to});
    t += duration;
    at = to;
  };
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const HumanGraspEmulator emulator(user_, GloveNoise{});
  for (size_t i = 0; i < moves.size(); ++i) {
    const ScriptedMove& m = moves[i];
    const SceneObject& o = *objects.at(m.object).object;
    const Checked& c = checked[i];
    const int gi = graspIndexOf(c.grasp);
    const double turn = wrapAngle(yawOf(c.to) - yawOf(c.from));

    // The hand's yaw at the grasp, relative to the person: a box is taken across a pair of
    // faces, the pair that keeps the wrist least twisted at both ends of the carry; a round
    // object anywhere, so that the wrist turns from -turn/2 to +turn/2.
    const GraspPlacement axes = graspPlacement(gi, user_.hand_scale, 0.05);
    const bool from_top = axes.hand_axes(2, 2) > 0.5;
    const double object_yaw = wrapAngle(yawOf(c.from) - person_yaw);
    double hand_yaw = -turn / 2;
    int quarter = 0;
    if (o.shape() == SceneObject::SHAPE_BOX) {
      double best = 1e9;
      for (int k = 0; k < 4; ++k) {
        const double g = wrapAngle(object_yaw + k * M_PI / 2);
        const double cost = std::max(std::abs(g), std::abs(g + turn));
        if (cost < best - 1e-9) best = cost, hand_yaw = g, quarter = k;
      }
    }
    // The object's size across the grasp: along the distal axis from the top, across the palm
    // from the side.
    double size = o.size_m().x();
    if (o.shape() == SceneObject::SHAPE_BOX) {
      const bool along_x = (quarter % 2 == 0) == from_top;
      size = along_x ? o.size_m().x() : o.size_m().y();
    }
    const GraspPlacement placement = graspPlacement(gi, user_.hand_scale, size);
    const Eigen::Vector3d wrist = user_.wrist_offset_rad * 0.3 + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 2 * kDeg;
    const Eigen::Matrix3d style = (Eigen::AngleAxisd(wrist(0), Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(wrist(1), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(wrist(2), Eigen::Vector3d::UnitX())).toRotationMatrix();
    Eigen::Isometry3d grasp_hand = Eigen::Isometry3d::Identity();
    grasp_hand.linear() = base_from_person * rotZ(hand_yaw) * style * placement.hand_axes;
    grasp_hand.translation() = c.from.translation() - grasp_hand.linear() * placement.object_in_hand_m;
    const Eigen::Isometry3d place_hand = c.to * c.from.inverse() * grasp_hand;

    const HandPosture final_posture = emulator.finalPosture(gi, size);
    const double opening = placement.preshape_opens ? std::clamp(user_.preshape_opening + 0.05 * n(rng), 0.15, 0.7) : 1.0;
    const HandPosture open = preshapeOf(final_posture, opening);
    const double hover = 0.07 + 0.03 * u(rng);
    const double lift = std::max(0.10, tallest + 0.05) + 0.02 * u(rng);
    const Eigen::Quaterniond qg(grasp_hand.linear()), qp(place_hand.linear());
    const Eigen::Vector3d pg = grasp_hand.translation(), pp = place_hand.translation();

    PlannedMove pm;
    pm.script = m;
    pm.object = m.object;
    pm.grasp = c.grasp;
    pm.placed = c.to;
    pm.start_s = t;
    go(Key{pg + hover * up, qg, open}, md * (0.5 + 1.0 * (pg - rest.p).norm()) * jitter());  // reach
    go(Key{pg, qg, open}, 0.6 * md * jitter());                                             // descend
    go(Key{pg, qg, final_posture}, (0.35 * md + 0.15) * jitter());                          // close
    pm.closed_s = t;
    go(Key{pg + lift * up, qg, final_posture}, 0.6 * md * jitter());                        // lift
    go(Key{pp + lift * up, qp, final_posture}, md * (0.5 + 1.0 * (pp - pg).norm()) * jitter());  // carry
    go(Key{pp, qp, final_posture}, 0.7 * md * jitter());                                    // lower
    pm.release_s = t;
    go(Key{pp, qp, open}, (0.35 * md + 0.1) * jitter());                                    // open
    go(Key{pp + hover * up, qp, open}, 0.5 * md * jitter());                                // rise
    go(rest, md * (0.5 + 1.0 * (pp - rest.p).norm()) * jitter());                           // back to rest
    go(rest, (0.4 + 0.3 * u(rng)) / speed);                                                 // pause
    moves_.push_back(std::move(pm));
  }
  end_s_ = t;
}

DemonstratingPerson::Key DemonstratingPerson::keyAt(double t_s) const {
  if (t_s <= segments_.front().start_s) return segments_.front().from;
  if (t_s >= end_s_) return segments_.back().to;
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                                   [](double t, const Segment& s) { return t < s.end_s; });
  const Segment& s = it == segments_.end() ? segments_.back() : *it;
  const double a = minimumJerk((t_s - s.start_s) / (s.end_s - s.start_s));
  return Key{s.from.p + a * (s.to.p - s.from.p), s.from.q.slerp(a, s.to.q), interpolate(s.from.posture, s.to.posture, a)};
}

bool DemonstratingPerson::poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) {
  const Key k = keyAt(t_s);
  const FingertipPositions tips = fingertips(user_.geometry, k.posture);
  const Eigen::Quaterniond q = k.q.normalized();
  const Eigen::Vector3d points[hal::kGloveSensors] = {k.p, k.p + q * tips.thumb_m, k.p + q * tips.index_m,
                                                      k.p + q * tips.little_m};
  for (int s = 0; s < hal::kGloveSensors; ++s) {
    for (int i = 0; i < 3; ++i) out[s].position_m[i] = points[s](i);
    out[s].quaternion[0] = q.w();
    out[s].quaternion[1] = q.x();
    out[s].quaternion[2] = q.y();
    out[s].quaternion[3] = q.z();
  }
  return t_s < end_s_;
}

size_t DemonstratingPerson::moveAt(double t_s) const {
  size_t m = 0;
  for (size_t i = 0; i < moves_.size(); ++i)
    if (t_s >= moves_[i].start_s) m = i;
  return m;
}

int DemonstratingPerson::holdingAt(double t_s) const {
  for (size_t i = 0; i < moves_.size(); ++i)
    if (t_s >= moves_[i].closed_s && t_s < moves_[i].release_s) return static_cast<int>(i);
  return -1;
}

Eigen::Isometry3d DemonstratingPerson::handPoseAt(double t_s) const {
  const Key k = keyAt(t_s);
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = k.q.normalized().toRotationMatrix();
  x.translation() = k.p;
  return x;
}

std::vector<VisualPart> DemonstratingPerson::handParts(double t_s) const {
  const Key k = keyAt(t_s);
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = k.q.normalized().toRotationMatrix();
  x.translation() = k.p;
  return sim::handParts(x, user_.geometry, fingertips(user_.geometry, k.posture), shoulder_);
}

}  // namespace apprentice::sim
