// Teaching the robot its objects through its scene camera (thesis 6.3.1, 5.3.1): the person
// clears the table, then stands each object of the scene alone on it where the scene says (a
// marked spot: the known pose of its stored view); the robot learns it by image differencing
// into an RFCH model and SIFT features with their places on the object. And looking: the
// objects' table poses from one frame of the scene camera.
#pragma once
#include <string>
#include <vector>

#include "host/link/sim_client.h"
#include "host/vision/camera.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "host/vision/table_perception.h"
#include "proto/sim.pb.h"

namespace apprentice::robot {

/// The pose on the table (x, y, heading about z) of a scene object's pose.
vision::TableObjectPose tablePoseOf(const sim::Pose3& pose);
/// The solid of a scene object as perception takes it.
vision::TableObjectSolid solidOf(const sim::SceneObject& object);

struct TaughtObjects {
  std::vector<vision::TableObject> learned;
  /// Objects the camera could not learn (too little texture in view, ...): name, reason.
  std::vector<std::pair<std::string, std::string>> not_learned;
};

/// Learns every object of `scene` with the simulator's scene camera: the scene without
/// objects, then each object alone at its pose in the scene (a cylinder also turned by
/// eighths of a turn, so its whole wrap is stored). Loads `scene` itself again at the end.
/// The arm should be out of the camera's view (the scene's initial joints). An object that
/// cannot be learned is listed with the reason; throws apprentice::Error when the simulator
/// refuses.
TaughtObjects teachSceneObjects(link::SimClient& sim, const sim::Scene& scene,
                                const vision::CalibratedCamera& calibration);

/// The objects on the table now, from one frame of `camera` (perceiveTableObjects).
std::vector<vision::PerceivedObject> perceiveTable(vision::Camera& camera, const vision::CalibratedCamera& calibration,
                                                   const std::vector<vision::TableObject>& objects);

}  // namespace apprentice::robot
