// Small hand-built scenes shared by the task tests.
#pragma once
#include <cmath>

#include "host/task/scene.h"

namespace apprentice::task::testing {

/// A box type of the given footprint and height with one grasp closing along x (fingers
/// at +-(sx/2 + 0.012)), a hand sphere above the top and optionally a camera sphere behind.
inline ObjectType boxType(const std::string& name, double sx, double sy, double h,
                          bool camera = true) {
  ObjectType t;
  t.name = name;
  t.size_m = Eigen::Vector2d(sx, sy);
  t.height_m = h;
  Grasp g;
  g.name = name + "_center";
  const double f = sx / 2 + 0.012;
  g.spheres.push_back({Eigen::Vector3d(f, 0, 0.02), 0.01});
  g.spheres.push_back({Eigen::Vector3d(-f, 0, 0.02), 0.01});
  g.spheres.push_back({Eigen::Vector3d(0, 0, h + 0.04), 0.03});
  if (camera) g.spheres.push_back({Eigen::Vector3d(0, -0.08, h + 0.06), 0.04});
  t.grasps.push_back(g);
  return t;
}

/// A roomy workspace where everything in [-0.5, 0.5]^2 is reachable.
inline Workspace roomyWorkspace() {
  Workspace w;
  w.x_min_m = -0.5;
  w.x_max_m = 0.5;
  w.y_min_m = -0.5;
  w.y_max_m = 0.5;
  w.base_m = Eigen::Vector2d(0, -2);
  w.reach_min_m = 0.1;
  w.reach_max_m = 5;
  w.wrist_yaw_limit_rad = M_PI;
  return w;
}

inline SceneObject object(const std::string& name, int type, Pose2 pose,
                          std::optional<Pose2> target = std::nullopt) {
  SceneObject o;
  o.name = name;
  o.type = type;
  o.pose = pose;
  o.target = target;
  return o;
}

/// Cubes (4 x 4 x 5 cm) in a roomy workspace with up to free_locations free-space locations,
/// objects to be added; narrow: the workspace a 25 x 10 cm strip from the origin instead.
inline Scene cubeScene(int free_locations, bool narrow = false) {
  Scene s;
  s.types = {boxType("cube", 0.04, 0.04, 0.05)};
  s.workspace = roomyWorkspace();
  if (narrow) {
    s.workspace.x_min_m = 0;
    s.workspace.x_max_m = 0.25;
    s.workspace.y_min_m = 0;
    s.workspace.y_max_m = 0.10;
  }
  s.free_space.max_locations = free_locations;
  return s;
}

/// Two independent cubes a and b, each to be moved 20 cm along x.
inline Scene twoCubesScene(int free_locations) {
  Scene s = cubeScene(free_locations);
  s.objects = {object("a", 0, Pose2{0, 0, 0}, Pose2{0.2, 0, 0}),
               object("b", 0, Pose2{0, 0.2, 0}, Pose2{0.2, 0.2, 0})};
  return s;
}

}  // namespace apprentice::task::testing
