// Test helpers: scene objects resting upright on the table.
#pragma once
#include <string>

#include "proto/sim.pb.h"

namespace apprentice::sim::testing {

/// An object of shape and full size (m; a cylinder's diameter in sx, sy unused) standing
/// on the table top (z = 0) at (x, y), unrotated.
inline SceneObject restingObject(const std::string& name, SceneObject::Shape shape, double x, double y,
                                 double sx, double sy, double sz, double mass_kg) {
  SceneObject o;
  o.set_name(name);
  o.set_shape(shape);
  o.mutable_size_m()->set_x(sx);
  o.mutable_size_m()->set_y(sy);
  o.mutable_size_m()->set_z(sz);
  o.set_mass_kg(mass_kg);
  o.mutable_pose()->mutable_position_m()->set_x(x);
  o.mutable_pose()->mutable_position_m()->set_y(y);
  o.mutable_pose()->mutable_position_m()->set_z(sz / 2);
  o.mutable_pose()->set_qw(1);
  return o;
}

}  // namespace apprentice::sim::testing
