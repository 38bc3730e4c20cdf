// Mapping between the task planner's scene (host/task: object types with named grasps, poses
// x, y, theta on the table) and the simulator's world (proto/sim.proto: boxes with size,
// mass and a 3-D pose), for executing plans on the simulated arm (thesis section 5.5.2).
#pragma once
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "host/task/scene.h"
#include "proto/sim.pb.h"

namespace apprentice::task_robot {

/// Widest object side the parallel-jaw gripper can close on (jaws open 0.085 m; 1 cm margin).
constexpr double kMaxGraspWidth_m = 0.075;

/// How planner objects become simulated bodies.
struct SimSceneOptions {
  double density_kg_m3 = 400.0;  ///< mass = density x box volume (light wood)
  double friction = 0.0;         ///< 0: the simulator's default (0.8)
};

/// The simulator scene of a planner scene: every object a box of its type's footprint and
/// height, standing on the table (its centre at half its height) at its current pose; the
/// table of the robot demo (1.6 x 1.2 m, top at z = 0). Objects of the types of
/// robotSceneSpec() carry a printed top face (printedTopOf) so the scene camera can learn
/// them and tell them apart; their sides keep a plain colour. Throws apprentice::Error when
/// an object's type is not graspable by the parallel jaws (see checkGripperFits).
sim::Scene simSceneFor(const task::Scene& scene, const SimSceneOptions& options = {});

/// The image printed on the top face of objects of type `type` ("opencv:NAME", one of
/// OpenCV's sample photographs), or "" for a type without one (plain colour). The box, block
/// and tape get graf1.png, graf3.png and messi5.jpg: of 21 sample photographs these kept the
/// most SIFT features on a 4 to 7 cm face seen by the scene camera, and perception found
/// each object in 59 of 60 random placements within 2 mm and 2 degrees (README). Only the top
/// is printed: one image on all four sides would let a side seen after a quarter turn match
/// the side that was learned, and pull the heading off by 90 degrees.
std::string printedTopOf(const std::string& type);

/// Throws apprentice::Error naming the type and grasp when a grasp closes across a side
/// wider than kMaxGraspWidth_m.
void checkGripperFits(const task::Scene& scene);

/// Width (m) of object type `type` across the jaws of grasp `g`: the extent of its
/// footprint along the grasp's closing axis (the grasp frame's x, rotated by the grasp yaw).
double graspWidth_m(const task::ObjectType& type, const task::Grasp& g);

/// Pose on the table plane of a 3-D pose: its centre's x, y and the yaw of its x axis.
task::Pose2 tablePoseOf(const Eigen::Isometry3d& pose);
/// Angle (rad) between the body's z axis and the vertical: 0 for an object standing upright.
double tilt_rad(const Eigen::Isometry3d& pose);

/// Where one of the planner's objects is: ground truth read back from the simulator, or what
/// the scene camera saw (see world_observer.h).
struct ObservedObject {
  std::string name;
  /// False when the object was looked for and not found (vision only); pose and table_pose
  /// are then meaningless.
  bool seen = true;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< 3-D, base frame
  task::Pose2 table_pose;                                  ///< projected on the table
  double tilt_rad = 0.0;
};

/// Picks the planner's objects out of the simulator's poses, in the planner's order. Throws
/// apprentice::Error naming the first planner object the simulator does not have.
std::vector<ObservedObject> observeObjects(const task::Scene& scene,
                                           const std::vector<sim::ObjectPose>& poses);

/// Sets every seen object's current pose in scene to the observed table pose.
void updateScenePoses(task::Scene& scene, const std::vector<ObservedObject>& observed);

/// Error of an object against its target, on the table plane.
struct GoalError {
  double position_error_m = 0.0;  ///< centre to target centre, horizontal
  double yaw_error_deg = 0.0;     ///< modulo the half turn a box is symmetric under
};
GoalError goalError(const task::Pose2& actual, const task::Pose2& target);

/// Tolerances of "an object is at its goal" (1 cm, 5 degrees, as the robot demo's placement).
struct GoalTolerance {
  double position_m = 0.01;
  double yaw_deg = 5.0;
};

/// TCP pose that applies planner grasp `g` to an object of `type` standing at `pose` (3-D):
/// tool pointing down, the jaws closing along the grasp's axis (object x turned by the grasp
/// yaw), centred over the grasp point, `depth_m` below the object's top (at most half its
/// height). Of the two jaw directions the one needing the smaller wrist turn from home (jaws
/// along +x of the base) is used; a parallel-jaw grasp is the same either way.
Eigen::Isometry3d graspTcp(const task::ObjectType& type, const task::Grasp& g,
                           const Eigen::Isometry3d& pose, double depth_m);

/// The task scene of the simulated arm: box (5 x 7 x 10 cm), block (4 x 6 x 5 cm) and tape
/// (6 x 6 x 5 cm, the roll modelled as a square box), each with grasps across its two sides
/// where they fit the jaws, collision spheres for the pads and the palm (from the simulated
/// gripper's geometry), and the workspace the arm reaches (x in [-0.65, -0.30] m, y in
/// [-0.30, 0.20] m, base at the origin). Objects stand at configuration 1 of the imitation
/// experiment, without targets.
task::SceneSpec robotSceneSpec();

}  // namespace apprentice::task_robot
