#include "host/task/scene.h"

#include <cmath>
#include <set>

#include "common/error.h"
#include "common/files.h"
#include "proto/task.pb.h"

namespace apprentice::task {

bool Workspace::reachable(const Eigen::Vector2d& point_m, double hand_yaw_rad) const {
  if (point_m.x() < x_min_m || point_m.x() > x_max_m || point_m.y() < y_min_m ||
      point_m.y() > y_max_m)
    return false;
  const Eigen::Vector2d d = point_m - base_m;
  const double r = d.norm();
  if (r < reach_min_m || r > reach_max_m) return false;
  const double bearing = std::atan2(d.y(), d.x());
  return std::abs(wrapAngle_rad(hand_yaw_rad - bearing)) <= wrist_yaw_limit_rad + 1e-12;
}

bool Workspace::containsFootprint(const Pose2& pose, const Eigen::Vector2d& size_m) const {
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      const Eigen::Vector2d c = toWorld(pose, Eigen::Vector2d(sx * size_m.x() / 2, sy * size_m.y() / 2));
      if (c.x() < x_min_m || c.x() > x_max_m || c.y() < y_min_m || c.y() > y_max_m) return false;
    }
  return true;
}

int Scene::findObject(const std::string& name) const {
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return static_cast<int>(i);
  return -1;
}

int Scene::objectIndex(const std::string& name, const std::string& what) const {
  const int i = findObject(name);
  if (i < 0) throw Error(what + ": unknown object '" + name + "' (not in the scene)");
  return i;
}

namespace {

void requireFinite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw Error(field + " is not a finite number");
}
void requirePositive(double v, const std::string& field) {
  requireFinite(v, field);
  if (v <= 0) throw Error(field + " must be positive, got " + std::to_string(v));
}
Pose2 poseFrom(double x, double y, double theta_deg, const std::string& field) {
  requireFinite(x, field + ".x");
  requireFinite(y, field + ".y");
  if (std::abs(x) > 100 || std::abs(y) > 100)
    throw Error(field + ": position (" + std::to_string(x) + ", " + std::to_string(y) +
                ") is more than 100 m from the origin (x, y are metres)");
  requireFinite(theta_deg, field + ".theta_deg");
  return Pose2{x, y, degToRad(wrapAngle_deg(theta_deg))};
}

}  // namespace

Scene sceneFromSpec(const SceneSpec& spec, const std::string& where) {
  const std::string w = where + ": ";
  Scene s;
  s.name = spec.name();
  if (!spec.has_workspace()) throw Error(w + "missing \"workspace\"");
  const auto& ws = spec.workspace();
  for (auto [v, f] : {std::pair{ws.x_min_m(), "x_min_m"}, {ws.x_max_m(), "x_max_m"},
                      {ws.y_min_m(), "y_min_m"}, {ws.y_max_m(), "y_max_m"},
                      {ws.base_x_m(), "base_x_m"}, {ws.base_y_m(), "base_y_m"},
                      {ws.reach_min_m(), "reach_min_m"}, {ws.reach_max_m(), "reach_max_m"},
                      {ws.wrist_yaw_limit_deg(), "wrist_yaw_limit_deg"}})
    requireFinite(v, w + "workspace." + f);
  if (!(ws.x_max_m() > ws.x_min_m()) || !(ws.y_max_m() > ws.y_min_m()))
    throw Error(w + "workspace: x_max_m/y_max_m must exceed x_min_m/y_min_m");
  if (ws.reach_min_m() < 0 || !(ws.reach_max_m() > ws.reach_min_m()))
    throw Error(w + "workspace: need 0 <= reach_min_m < reach_max_m");
  if (!(ws.wrist_yaw_limit_deg() > 0) || ws.wrist_yaw_limit_deg() > 180)
    throw Error(w + "workspace.wrist_yaw_limit_deg must be in (0, 180]");
  s.workspace = Workspace{ws.x_min_m(), ws.x_max_m(), ws.y_min_m(), ws.y_max_m(),
                          Eigen::Vector2d(ws.base_x_m(), ws.base_y_m()), ws.reach_min_m(),
                          ws.reach_max_m(), degToRad(ws.wrist_yaw_limit_deg())};

  std::set<std::string> grasp_names;
  for (int t = 0; t < spec.object_types_size(); ++t) {
    const auto& ts = spec.object_types(t);
    const std::string f = w + "object_types[" + std::to_string(t) + "]";
    if (ts.name().empty()) throw Error(f + ".name is empty");
    for (const auto& other : s.types)
      if (other.name == ts.name()) throw Error(f + ": duplicate type '" + ts.name() + "'");
    ObjectType type;
    type.name = ts.name();
    requirePositive(ts.size_x_m(), f + ".size_x_m");
    requirePositive(ts.size_y_m(), f + ".size_y_m");
    requirePositive(ts.height_m(), f + ".height_m");
    type.size_m = Eigen::Vector2d(ts.size_x_m(), ts.size_y_m());
    type.height_m = ts.height_m();
    if (ts.grasps_size() == 0) throw Error(f + " ('" + ts.name() + "') has no grasps");
    for (int g = 0; g < ts.grasps_size(); ++g) {
      const auto& gs = ts.grasps(g);
      const std::string gf = f + ".grasps[" + std::to_string(g) + "]";
      if (gs.name().empty()) throw Error(gf + ".name is empty");
      if (!grasp_names.insert(gs.name()).second)
        throw Error(gf + ": grasp name '" + gs.name() + "' is used twice (must be unique)");
      Grasp grasp;
      grasp.name = gs.name();
      requireFinite(gs.point_x_m(), gf + ".point_x_m");
      requireFinite(gs.point_y_m(), gf + ".point_y_m");
      requireFinite(gs.yaw_deg(), gf + ".yaw_deg");
      grasp.point_m = Eigen::Vector2d(gs.point_x_m(), gs.point_y_m());
      grasp.yaw_rad = degToRad(gs.yaw_deg());
      for (int k = 0; k < gs.spheres_size(); ++k) {
        const auto& sp = gs.spheres(k);
        const std::string sf = gf + ".spheres[" + std::to_string(k) + "]";
        requireFinite(sp.x_m(), sf + ".x_m");
        requireFinite(sp.y_m(), sf + ".y_m");
        requireFinite(sp.z_m(), sf + ".z_m");
        requirePositive(sp.radius_m(), sf + ".radius_m");
        grasp.spheres.push_back({Eigen::Vector3d(sp.x_m(), sp.y_m(), sp.z_m()), sp.radius_m()});
      }
      type.grasps.push_back(std::move(grasp));
    }
    s.types.push_back(std::move(type));
  }

  for (int i = 0; i < spec.objects_size(); ++i) {
    const auto& os = spec.objects(i);
    const std::string f = w + "objects[" + std::to_string(i) + "]";
    if (os.name().empty()) throw Error(f + ".name is empty");
    if (s.findObject(os.name()) >= 0) throw Error(f + ": duplicate object '" + os.name() + "'");
    SceneObject o;
    o.name = os.name();
    for (size_t t = 0; t < s.types.size(); ++t)
      if (s.types[t].name == os.type()) o.type = static_cast<int>(t);
    if (o.type < 0) throw Error(f + " ('" + os.name() + "'): unknown type '" + os.type() + "'");
    o.pose = poseFrom(os.x(), os.y(), os.theta_deg(), f);
    if (os.has_target())
      o.target = poseFrom(os.target().x(), os.target().y(), os.target().theta_deg(), f + ".target");
    s.objects.push_back(std::move(o));
  }
  if (s.objects.empty()) throw Error(w + "the scene has no objects");
  if (s.objects.size() > 60) throw Error(w + "at most 60 objects are supported");

  if (spec.has_free_space()) {
    const auto& fs = spec.free_space();
    if (fs.has_grid_m()) {
      requirePositive(fs.grid_m(), w + "free_space.grid_m");
      s.free_space.grid_m = fs.grid_m();
    }
    if (fs.has_angle_step_deg()) {
      requirePositive(fs.angle_step_deg(), w + "free_space.angle_step_deg");
      if (fs.angle_step_deg() > 360) throw Error(w + "free_space.angle_step_deg exceeds 360");
      s.free_space.angle_step_rad = degToRad(fs.angle_step_deg());
    }
    if (fs.has_max_locations()) {
      if (fs.max_locations() > 8) throw Error(w + "free_space.max_locations must be at most 8");
      s.free_space.max_locations = static_cast<int>(fs.max_locations());
    }
  }
  const double cells = (s.workspace.x_max_m - s.workspace.x_min_m) / s.free_space.grid_m *
                       (s.workspace.y_max_m - s.workspace.y_min_m) / s.free_space.grid_m;
  const double candidates = cells * (2 * M_PI / s.free_space.angle_step_rad);
  if (candidates > 2e6)
    throw Error(w + "free_space: grid_m and angle_step_deg are too fine for the workspace (" +
                std::to_string(static_cast<long long>(candidates)) + " candidates, at most 2e6)");
  return s;
}

Scene loadScene(const std::string& path) {
  SceneSpec spec;
  readJsonFile(path, spec);
  return sceneFromSpec(spec, path);
}

}  // namespace apprentice::task
