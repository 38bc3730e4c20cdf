#include "host/task/planning_problem.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace apprentice::task {

namespace {
constexpr double kSamePosition_m = 1e-3;   // an object this close to its target is there
constexpr double kSameAngle_rad = 0.5 * M_PI / 180;

bool samePose(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) < kSamePosition_m &&
         std::abs(wrapAngle_rad(a.theta_rad - b.theta_rad)) < kSameAngle_rad;
}
}  // namespace

bool PlanningProblem::collides(int o1, const Pose2& p1, int grasp, int o2, const Pose2& p2) const {
  const ObjectType& t1 = scene_.typeOf(o1);
  const ObjectType& t2 = scene_.typeOf(o2);
  // Bounding circles first: most pairs are far apart, and the exact tests are not free.
  const int ty1 = scene_.objects[o1].type, ty2 = scene_.objects[o2].type;
  const double reach = std::max(body_radius_[ty1], grasp_radius_[ty1][grasp]) + body_radius_[ty2];
  if (std::hypot(p1.x_m - p2.x_m, p1.y_m - p2.y_m) > reach) return false;
  // Step 1 of section 5.3.2: the two bodies themselves (2-D, objects stand upright).
  if (footprintsOverlap(p1, t1.size_m, p2, t2.size_m)) return true;
  // Step 2: each collision sphere of the grasp against the other object's box (3-D).
  for (const CollisionSphere& s : t1.grasps.at(grasp).spheres) {
    const Eigen::Vector2d c = toWorld(p1, s.centre_m.head<2>());
    if (sphereIntersectsBox(Eigen::Vector3d(c.x(), c.y(), s.centre_m.z()), s.radius_m, p2,
                            t2.size_m, t2.height_m))
      return true;
  }
  return false;
}

bool PlanningProblem::reachable(int object, const Pose2& p, int grasp) const {
  // Step 3 of section 5.3.2: kinematic constraints and limited reachability (fig. 5.6).
  const Grasp& g = scene_.typeOf(object).grasps.at(grasp);
  return scene_.workspace.reachable(toWorld(p, g.point_m), p.theta_rad + g.yaw_rad);
}

int PlanningProblem::slotOf(int object, int location) const {
  for (int s = 0; s < num_slots_; ++s)
    if (slot_loc_[object * num_slots_ + s] == location && location >= 0) return s;
  return -1;
}

PlanningProblem::PlanningProblem(Scene scene, const std::vector<ObjectOrder>& orders)
    : scene_(std::move(scene)) {
  const int n = numObjects();
  if (n == 0) throw Error("planning problem: the scene has no objects");
  for (const ObjectType& t : scene_.types) {
    max_grasps_ = std::max(max_grasps_, static_cast<int>(t.grasps.size()));
    body_radius_.push_back(t.size_m.norm() / 2);
    grasp_radius_.emplace_back();
    for (const Grasp& g : t.grasps) {
      double r = 0;
      for (const CollisionSphere& sp : g.spheres) r = std::max(r, sp.centre_m.head<2>().norm() + sp.radius_m);
      grasp_radius_.back().push_back(r);
    }
  }

  // Sources and targets first, so the free-space search can score against them.
  for (int o = 0; o < n; ++o) {
    const SceneObject& obj = scene_.objects[o];
    locations_.push_back({"loc_" + obj.name + "_s", LocationKind::kSource, o, obj.pose});
    if (obj.target) locations_.push_back({"loc_" + obj.name + "_t", LocationKind::kTarget, o, *obj.target});
  }
  searchFreeSpace();
  num_slots_ = 2 + static_cast<int>(free_.size());
  slot_loc_.assign(static_cast<size_t>(n) * num_slots_, -1);
  for (size_t l = 0; l < locations_.size(); ++l) {
    const Location& loc = locations_[l];
    if (loc.kind == LocationKind::kSource) slot_loc_[loc.owner * num_slots_ + 0] = static_cast<int>(l);
    if (loc.kind == LocationKind::kTarget) slot_loc_[loc.owner * num_slots_ + 1] = static_cast<int>(l);
  }
  for (int o = 0; o < n; ++o)
    for (size_t k = 0; k < free_.size(); ++k) slot_loc_[o * num_slots_ + 2 + k] = free_[k];

  initial_slot_.assign(n, 0);
  for (int o = 0; o < n; ++o)
    if (hasTarget(o) && samePose(scene_.objects[o].pose, *scene_.objects[o].target))
      initial_slot_[o] = 1;

  // graspable(l, g) and collision(l1, l2, g) for every object, slot and grasp.
  graspable_.assign(static_cast<size_t>(n) * num_slots_ * max_grasps_, 0);
  blockers_.assign(static_cast<size_t>(n) * num_slots_ * max_grasps_ * n, 0);
  for (int o1 = 0; o1 < n; ++o1)
    for (int s1 = 0; s1 < num_slots_; ++s1) {
      if (slotLocation(o1, s1) < 0) continue;
      const Pose2& p1 = slotPose(*this, o1, s1);
      for (int g = 0; g < numGrasps(o1); ++g) {
        graspable_[(o1 * num_slots_ + s1) * max_grasps_ + g] = reachable(o1, p1, g) ? 1 : 0;
        uint64_t* mask = &blockers_[static_cast<size_t>((o1 * num_slots_ + s1) * max_grasps_ + g) * n];
        for (int o2 = 0; o2 < n; ++o2) {
          if (o2 == o1) continue;
          for (int s2 = 0; s2 < num_slots_; ++s2) {
            if (slotLocation(o2, s2) < 0) continue;
            if (collides(o1, p1, g, o2, slotPose(*this, o2, s2))) mask[o2] |= uint64_t{1} << s2;
          }
        }
      }
    }

  // Advice and learned orders become mustOccurBefore between target locations (5.3.4).
  for (const ObjectOrder& ord : orders) {
    if (ord.before < 0 || ord.before >= n || ord.after < 0 || ord.after >= n)
      throw Error("planning problem: order names an object index out of range");
    for (int o : {ord.before, ord.after})
      if (!hasTarget(o))
        throw Error("planning problem: constraint on '" + scene_.objects[o].name +
                    "', which has no target location");
    if (ord.before == ord.after)
      throw Error("planning problem: '" + scene_.objects[ord.before].name +
                  "' cannot be placed before itself");
    if (initial_slot_[ord.before] == 1) continue;  // already met
    constraints_.push_back({ord.before, slotLocation(ord.before, 1), ord.after,
                            slotLocation(ord.after, 1)});
  }
}

void PlanningProblem::searchFreeSpace() {
  const Workspace& ws = scene_.workspace;
  const FreeSpaceOptions& fo = scene_.free_space;
  const int n = numObjects();
  if (fo.max_locations <= 0) return;
  // The fixed locations the candidates are scored against: every source and target.
  struct Fixed { int object; Pose2 pose; };
  std::vector<Fixed> fixed;
  for (const Location& l : locations_) fixed.push_back({l.owner, l.pose});

  double max_reach = 0, max_body = 0;
  for (size_t t = 0; t < scene_.types.size(); ++t) {
    max_body = std::max(max_body, body_radius_[t]);
    for (double r : grasp_radius_[t]) max_reach = std::max(max_reach, r);
    max_reach = std::max(max_reach, body_radius_[t]);
  }
  max_reach += max_body;
  std::vector<const Fixed*> near;
  const int angles = std::max(1, static_cast<int>(std::floor(2 * M_PI / fo.angle_step_rad + 1e-9)));
  for (double x = ws.x_min_m; x <= ws.x_max_m + 1e-9; x += fo.grid_m)
    for (double y = ws.y_min_m; y <= ws.y_max_m + 1e-9; y += fo.grid_m)
      for (int a = 0; a < angles; ++a) {
        const Pose2 c{x, y, wrapAngle_rad(a * fo.angle_step_rad)};
        // Only fixed locations within the largest interaction distance can collide.
        near.clear();
        for (const Fixed& f : fixed)
          if (std::hypot(f.pose.x_m - c.x_m, f.pose.y_m - c.y_m) <= max_reach) near.push_back(&f);
        int collisions = 0;
        bool usable = false;
        for (int o = 0; o < n; ++o) {
          const ObjectType& t = scene_.typeOf(o);
          const bool fits = ws.containsFootprint(c, t.size_m);
          for (int g = 0; g < static_cast<int>(t.grasps.size()); ++g) {
            if (!fits || !reachable(o, c, g)) {
              ++collisions;  // an unusable grasp counts like a collision
              continue;
            }
            usable = true;
            for (const Fixed* f : near) {
              if (f->object == o) continue;
              if (collides(o, c, g, f->object, f->pose)) ++collisions;
            }
          }
          if (!fits) continue;
          // The other direction: grasping the objects at their places with o standing here.
          for (const Fixed* f : near) {
            if (f->object == o) continue;
            for (int g2 = 0; g2 < numGrasps(f->object); ++g2)
              if (collides(f->object, f->pose, g2, o, c)) ++collisions;
          }
        }
        if (usable) candidates_.push_back({c, collisions});
      }
  std::stable_sort(candidates_.begin(), candidates_.end(),
                   [](const FreeSpaceCandidate& a, const FreeSpaceCandidate& b) {
                     return a.collisions < b.collisions;
                   });
  // Largest footprint of any type: chosen free locations must not overlap for it.
  Eigen::Vector2d big = Eigen::Vector2d::Zero();
  for (const ObjectType& t : scene_.types)
    if (t.size_m.norm() > big.norm()) big = t.size_m;
  std::vector<Pose2> chosen;
  for (const FreeSpaceCandidate& c : candidates_) {
    if (static_cast<int>(chosen.size()) >= fo.max_locations) break;
    bool clear = true;
    for (const Pose2& p : chosen)
      if (footprintsOverlap(p, big, c.pose, big)) clear = false;
    if (!clear) continue;
    chosen.push_back(c.pose);
    free_.push_back(static_cast<int>(locations_.size()));
    locations_.push_back({"free" + std::to_string(chosen.size()), LocationKind::kFree, -1, c.pose});
  }
}

}  // namespace apprentice::task
