// A planning scene (figs. 5.5 to 5.9): object types with their predefined grasps and
// collision spheres, the objects on the table with current and target poses, and the arm's
// reachable workspace. The description only; planning state lives in the planner.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "host/task/geometry.h"

namespace apprentice::task {

class SceneSpec;  // proto, see proto/task.proto (declared in namespace apprentice::task)

/// A collision sphere of a grasp in the grasped object's frame (fig. 5.8).
struct CollisionSphere {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  ///< x, y in the object frame; z = altitude
  double radius_m = 0;                                 ///< metres
};

/// A predefined grasp type (fig. 5.7), e.g. "box_center".
struct Grasp {
  std::string name;
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();  ///< where the hand closes, object frame
  double yaw_rad = 0;                                 ///< hand yaw relative to the object
  std::vector<CollisionSphere> spheres;               ///< fingers, hand, camera
};

/// A type of box standing on the table.
struct ObjectType {
  std::string name;
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();  ///< footprint sides along object x, y
  double height_m = 0;
  std::vector<Grasp> grasps;
};

/// The reachability model of the arm (fig. 5.6).
struct Workspace {
  double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;  ///< table area the arm works in
  Eigen::Vector2d base_m = Eigen::Vector2d::Zero();           ///< arm base on the table plane
  double reach_min_m = 0, reach_max_m = 0;                    ///< annulus of hand positions
  double wrist_yaw_limit_rad = M_PI;  ///< max |hand yaw - bearing from the base|

  /// True when the hand can close at point_m (world) with the given world hand yaw.
  bool reachable(const Eigen::Vector2d& point_m, double hand_yaw_rad) const;
  /// True when the whole footprint lies inside the table rectangle.
  bool containsFootprint(const Pose2& pose, const Eigen::Vector2d& size_m) const;
};

/// An object on the table.
struct SceneObject {
  std::string name;
  int type = -1;               ///< index into Scene::types
  Pose2 pose;                  ///< where it stands now
  std::optional<Pose2> target; ///< where the task wants it; none: no goal
};

/// Free-space search settings (section 5.3.3).
struct FreeSpaceOptions {
  double grid_m = 0.05;              ///< position step
  double angle_step_rad = M_PI / 3;  ///< orientation step (60 degrees)
  int max_locations = 2;             ///< how many free locations to offer the planner
};

/// The whole planning scene.
struct Scene {
  std::string name;
  std::vector<ObjectType> types;
  std::vector<SceneObject> objects;
  Workspace workspace;
  FreeSpaceOptions free_space;

  /// Index of the named object or -1.
  int findObject(const std::string& name) const;
  /// Index of the named object; throws Error naming `what` and the object when unknown.
  int objectIndex(const std::string& name, const std::string& what) const;
  const ObjectType& typeOf(int object) const { return types.at(objects.at(object).type); }
};

/// Builds a Scene from its file form, validating every field; `where` (a path) prefixes
/// the message of the apprentice::Error thrown on bad input.
Scene sceneFromSpec(const apprentice::task::SceneSpec& spec, const std::string& where);
/// readJsonFile + sceneFromSpec.
Scene loadScene(const std::string& path);

}  // namespace apprentice::task
