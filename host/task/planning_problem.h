// A task planning problem grounded once into integer ids (sections 5.3 to 5.3.4): the
// locations (each object's source and target, plus free locations from the free-space search
// of section 5.3.3), and the predicates graspable(l, g), collision(l1, l2, g) and
// mustOccurBefore(o1, l1, o2, l2) evaluated from the scene geometry.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "host/task/scene.h"

namespace apprentice::task {

/// What a location is for.
enum class LocationKind { kSource, kTarget, kFree };

/// A named place on the table, e.g. "loc_box_s", "loc_box_t", "free1".
struct Location {
  std::string name;
  LocationKind kind = LocationKind::kFree;
  int owner = -1;  ///< object whose source/target this is; -1 for a free location
  Pose2 pose;      ///< pose an object standing there has
};

/// mustOccurBefore(o1, l1, o2, l2): o1 must be put down at l1 before o2 may be put down at
/// l2 (global location ids).
struct MustOccurBefore {
  int object_before = -1;
  int location_before = -1;
  int object_after = -1;
  int location_after = -1;
};

/// "Object a's target placement must come before object b's" (advice or learned constraint).
struct ObjectOrder {
  int before = -1;  ///< object index
  int after = -1;   ///< object index
};

/// One free-space candidate as scored by the search of section 5.3.3.
struct FreeSpaceCandidate {
  Pose2 pose;
  int collisions = 0;  ///< collisions (and unreachable grasps) over all objects and grasps
};

/// The grounded problem. Object o may stand at its slots: 0 = its source, 1 = its target
/// (if it has one), 2 + k = free location k; every object has the same number of slots.
class PlanningProblem {
 public:
  /// Grounds `scene`: runs the free-space search, evaluates all predicates, and turns the
  /// object orders into mustOccurBefore facts between target locations (those already met
  /// in the initial state are dropped). Throws Error on orders naming objects without target.
  PlanningProblem(Scene scene, const std::vector<ObjectOrder>& orders);

  const Scene& scene() const { return scene_; }
  int numObjects() const { return static_cast<int>(scene_.objects.size()); }
  int numSlots() const { return num_slots_; }
  int maxGrasps() const { return max_grasps_; }
  int numGrasps(int object) const {
    return static_cast<int>(scene_.typeOf(object).grasps.size());
  }
  const std::string& graspName(int object, int grasp) const {
    return scene_.typeOf(object).grasps.at(grasp).name;
  }
  const std::vector<Location>& locations() const { return locations_; }
  /// Global location id of object o's slot, or -1 (slot 1 of an object without target).
  int slotLocation(int object, int slot) const { return slot_loc_[object * num_slots_ + slot]; }
  /// Slot of global location id `location` for object o, or -1 if o may not stand there.
  int slotOf(int object, int location) const;
  /// Free locations (global ids), best first.
  const std::vector<int>& freeLocations() const { return free_; }
  /// The scored free-space candidates the free locations were chosen from, best first.
  const std::vector<FreeSpaceCandidate>& freeSpaceCandidates() const { return candidates_; }

  /// Slot object o stands at initially (1 when it already stands at its target).
  int initialSlot(int object) const { return initial_slot_[object]; }
  bool hasTarget(int object) const { return slotLocation(object, 1) >= 0; }

  /// graspable(l, g) for object o at slot: the arm can apply grasp g there (reachability).
  bool graspable(int object, int slot, int grasp) const {
    return graspable_[(object * num_slots_ + slot) * max_grasps_ + grasp] != 0;
  }
  /// collision(l1, l2, g): applying grasp g to object o1 at slot1 collides with object o2
  /// standing at slot2 (footprints overlap, or a collision sphere of g hits o2's box).
  bool collision(int o1, int slot1, int grasp, int o2, int slot2) const {
    return (blockers(o1, slot1, grasp)[o2] >> slot2) & 1u;
  }
  /// For object o1 at slot1 with grasp g: per other object, the mask of its slots that
  /// collide. The planner tests preconditions with these.
  const uint64_t* blockers(int o1, int slot1, int grasp) const {
    return &blockers_[static_cast<size_t>((o1 * num_slots_ + slot1) * max_grasps_ + grasp) *
                      numObjects()];
  }
  /// The mustOccurBefore facts still to be met in the initial state.
  const std::vector<MustOccurBefore>& constraints() const { return constraints_; }

  /// The collision test the grounding uses, for any poses (exposed for tests and the
  /// free-space search): grasp g applied to o1 at p1 while o2 stands at p2.
  bool collides(int o1, const Pose2& p1, int grasp, int o2, const Pose2& p2) const;
  /// Whether grasp g of object o can be applied with o at pose p.
  bool reachable(int object, const Pose2& p, int grasp) const;

 private:
  void searchFreeSpace();
  Scene scene_;
  std::vector<double> body_radius_;                 // per type: half-diagonal of the footprint
  std::vector<std::vector<double>> grasp_radius_;   // per type, grasp: farthest sphere reach
  int num_slots_ = 2;
  int max_grasps_ = 1;
  std::vector<Location> locations_;
  std::vector<int> slot_loc_;
  std::vector<int> free_;
  std::vector<FreeSpaceCandidate> candidates_;
  std::vector<int> initial_slot_;
  std::vector<uint8_t> graspable_;
  std::vector<uint64_t> blockers_;
  std::vector<MustOccurBefore> constraints_;
};

/// The pose of object o's slot in problem p.
inline const Pose2& slotPose(const PlanningProblem& p, int object, int slot) {
  return p.locations().at(p.slotLocation(object, slot)).pose;
}

}  // namespace apprentice::task
