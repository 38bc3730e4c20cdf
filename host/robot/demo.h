// The demo of the foundation: the simulated robot picks an object from the table and places
// it at a target pose, checked against the simulator's ground truth.
#pragma once
#include <string>

#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/pick_place.h"

namespace apprentice::robot {

/// The demo's table: a box to move, a cylinder and a second box standing beside it.
sim::Scene demoScene();

struct PlaceResult {
  bool success = false;            ///< within the tolerances below
  double position_error_m = 0.0;   ///< object centre to target centre (3-D)
  double orientation_error_deg = 0.0;  ///< rotation between object and target, modulo the
                                       ///< object's symmetry (half turn for a box)
  Eigen::Vector3d final_position_m = Eigen::Vector3d::Zero();
  double final_theta_deg = 0.0;
  double sim_time_s = 0.0;         ///< simulated (firmware) time the task took
};

/// Tolerances of a successful placement: 1 cm and 5 degrees.
constexpr double kPlaceTolerance_m = 0.01;
constexpr double kPlaceTolerance_deg = 5.0;

/// Picks `object` where the simulator says it is and places it at `target`; then measures
/// where it ended. The robot first goes to its home posture.
PlaceResult pickAndPlace(link::LinkClient& link, link::SimClient& sim, const sim::Scene& scene,
                         const std::string& object, const TablePose& target,
                         const PickPlaceOptions& o = {});

/// Error of an object's pose against a target on the table.
PlaceResult measurePlacement(const sim::SceneObject& object, const Eigen::Isometry3d& actual,
                             const TablePose& target, double table_z_m);

/// The object of that name in scene; throws apprentice::Error listing the names if absent.
const sim::SceneObject& findObject(const sim::Scene& scene, const std::string& name);

/// Home posture of the arm (tool down above the table).
Joints homeJoints();

}  // namespace apprentice::robot
