// The simulated person who demonstrates a task on the table (thesis ch. 5): wearing the data
// glove, they pick up the scene's objects one after another and put them down where a script
// says, as a person would. Each move: from a rest pose in front of the table (opposite the
// robot) the hand reaches to above the object while forming a preshape, descends, closes to
// the grasp type's final posture for the object's size, lifts, carries the object to above the
// target while turning it to the target heading, lowers it, opens (the release), rises, goes
// back to rest and pauses. Every segment is a minimum-jerk motion; durations come from the
// person's speed (HumanUser::mean_duration_s), with small per-seed variation in timing, heights
// and wrist angles.
//
// Frames: in simulation the glove's transmitter frame IS the robot base frame (z up); the
// person stands at the table edge farthest from the robot base along x, facing the robot, so
// the transmitter frame's x points away from them as human_hand.h assumes (or towards them
// when the robot is on the other side). The hand frame is that of human_hand.h.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "hal/glove.h"
#include "proto/sim.pb.h"
#include "sim/glove/hand_motion.h"
#include "sim/human_hand/human_hand.h"
#include "sim/robot/sim_world.h"

namespace apprentice::sim {

/// One scripted move: put `object` down at (x_m, y_m) on the table, turned theta_deg about
/// the vertical, taken with grasp type `grasp` (a name of emulatedGraspNames(); empty: the
/// person's own choice, defaultGrasp()).
struct ScriptedMove {
  std::string object;
  double x_m = 0, y_m = 0, theta_deg = 0;
  std::string grasp;
};

/// How far the person reaches: a target is reachable if it is on the table top (its footprint
/// 1 cm inside the edges) and its centre within reach_m of the shoulder.
constexpr double kPersonReach_m = 0.9;

/// The grasp type a person takes an upright object with, by shape and size: a cylinder is
/// wrapped (small_diameter up to 3.5 cm across, medium_wrap up to 6 cm, large_diameter
/// beyond); a box is taken with the fingertips (three_finger_thumb when its narrower side is
/// up to 6 cm, four_finger_thumb up to 8 cm) or wrapped (large_diameter beyond).
std::string defaultGrasp(const SceneObject& object);

class DemonstratingPerson final : public HandMotionSource {
 public:
  /// Plans the whole demonstration on `scene` (its objects where they stand now: the scene's
  /// poses, or the world's current ones when given). seed draws the person
  /// (HumanUser::fromSeed) and their variation; speed > 0 divides every duration. Throws
  /// apprentice::Error naming the move and field at fault, before anything is planned: no
  /// moves, an unknown object, a non-finite number, a target off the table or out of reach, an
  /// unknown grasp type (or the platform grasp, which needs the object off the table), a
  /// target overlapping another object's footprint where it stands at that move, an object
  /// that is not upright, a bad speed.
  DemonstratingPerson(const Scene& scene, const std::vector<ObjectPose>& current_poses,
                      std::vector<ScriptedMove> moves, uint64_t seed, double speed = 1.0);

  /// The glove's four true sensor poses at t_s since the start (transmitter = base frame);
  /// false once the demonstration is over (the hand rests at the rest pose).
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override;

  size_t moveCount() const { return moves_.size(); }
  const ScriptedMove& move(size_t i) const { return moves_[i].script; }
  /// The grasp type move i is taken with.
  const std::string& grasp(size_t i) const { return moves_[i].grasp; }
  /// When the hand has closed on move i's object, and when it starts to open on the table (s).
  double graspClosedTime_s(size_t i) const { return moves_[i].closed_s; }
  double releaseTime_s(size_t i) const { return moves_[i].release_s; }
  /// When move i starts (the hand leaves the rest pose) and the whole demonstration ends.
  double moveStartTime_s(size_t i) const { return moves_[i].start_s; }
  double endTime_s() const { return end_s_; }
  /// The move under way at t (the last one after the end).
  size_t moveAt(double t_s) const;
  /// The move whose object the hand holds at t, or -1 when it holds nothing.
  int holdingAt(double t_s) const;
  /// The back-of-hand sensor's pose at t.
  Eigen::Isometry3d handPoseAt(double t_s) const;
  /// Where move i puts its object down: the scripted pose, its bottom 0.3 mm above the table.
  Eigen::Isometry3d placedPose(size_t i) const { return moves_[i].placed; }
  /// The hand and forearm as the cameras see them at t (visual parts in the base frame).
  std::vector<VisualPart> handParts(double t_s) const;
  const HumanUser& user() const { return user_; }
  /// The person's right shoulder (base frame), where the reach is measured from.
  const Eigen::Vector3d& shoulder_m() const { return shoulder_; }

 private:
  struct Key {  // a hand pose the motion passes through
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
    HandPosture posture;
  };
  struct Segment {
    double start_s, end_s;
    Key from, to;
  };
  struct PlannedMove {
    ScriptedMove script;
    std::string object;
    std::string grasp;
    Eigen::Isometry3d placed;
    double start_s = 0, closed_s = 0, release_s = 0;
  };
  Key keyAt(double t_s) const;

  HumanUser user_;
  Eigen::Vector3d shoulder_;
  std::vector<PlannedMove> moves_;
  std::vector<Segment> segments_;
  double end_s_ = 0;
};

}  // namespace apprentice::sim
