// Where a task run learns where the objects are (thesis 5.5.2): the simulator's ground truth
// (for comparison, and for runs on a simulator that serves it), or the robot's own eyes: the
// arm parks out of the scene camera's view, one frame is taken and the learned objects are
// found in it (5.3.1, host/robot/object_teaching.h). The run plans, checks for slips (F2) and
// displaced objects (F3) and decides whether the goal is reached only from what its observer
// says; with vision, ground truth is read after the run, to score (scoreWithGroundTruth).
#pragma once
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/task/scene.h"
#include "host/task_robot/scene_mapping.h"
#include "host/vision/camera.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"

namespace apprentice::task_robot {

/// Where the object in the hand sits, as known after a pick.
struct HeldObject {
  Eigen::Isometry3d object = Eigen::Isometry3d::Identity();  ///< object pose, base frame
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();     ///< TCP pose at that moment
};

/// A source of object poses for a task run.
class WorldObserver {
 public:
  virtual ~WorldObserver() = default;
  /// "ground-truth" or "vision": the report's `perception`.
  virtual std::string name() const = 0;
  /// Throws apprentice::Error when this observer can never see one of the scene's objects
  /// (the simulator does not have it; no model was learned for it), naming it.
  virtual void check(const task::Scene& scene) = 0;
  /// Where the scene's objects are now, in the scene's order; an object not found has
  /// seen = false. May move the arm (vision parks it out of the camera's view); the caller
  /// moves it back. Throws apprentice::Error when the sensor or the robot fails.
  virtual std::vector<ObservedObject> look(const task::Scene& scene) = 0;
  /// Where `name`, just picked and lifted, sits in the hand: `seen` is where it was observed
  /// before the pick, `tcp_at_grasp` the TCP when the jaws closed and `tcp_now` the TCP now.
  virtual HeldObject held(const std::string& name, const ObservedObject& seen, const Eigen::Isometry3d& tcp_at_grasp,
                          const Eigen::Isometry3d& tcp_now) = 0;
};

/// Object poses from the simulator's ground truth (sim get_poses), the object in the hand
/// read after the lift: the path of the runs before vision, with the same results.
class GroundTruthObserver : public WorldObserver {
 public:
  explicit GroundTruthObserver(link::SimClient& sim) : sim_(sim) {}
  std::string name() const override { return "ground-truth"; }
  /// Throws when the simulator's world lacks an object of the scene.
  void check(const task::Scene& scene) override;
  /// Throws (observeObjects) when the simulator lacks an object: with ground truth that is
  /// bad input, not a failure of the run.
  std::vector<ObservedObject> look(const task::Scene& scene) override;
  HeldObject held(const std::string& name, const ObservedObject& seen, const Eigen::Isometry3d& tcp_at_grasp,
                  const Eigen::Isometry3d& tcp_now) override;

 private:
  link::SimClient& sim_;
};

/// Choices of VisionObserver.
struct VisionObserverOptions {
  /// Frames taken when an object is missing from the first: a second frame (its own camera
  /// noise) often finds an object that fell just short of the inlier count.
  int frames = 2;
  double table_z_m = 0.0;  ///< height of the table top, base frame
};

/// Object poses from the scene camera: the arm parks at robot::cameraClearJoints(), one frame
/// is grabbed and perceiveTable() finds the learned objects; each object stands upright at
/// the height of its type (the camera cannot see a small tilt: an object that tilted far
/// shows its top face off the table plane and is no longer found, and so counts as missing).
/// The object in the hand is assumed to sit as it was seen before the pick.
class VisionObserver : public WorldObserver {
 public:
  /// link, camera and the vectors must outlive this. Throws apprentice::Error when the
  /// calibration has no pose on the table (base_from_camera) or there are no models.
  VisionObserver(link::LinkClient& link, vision::Camera& camera, const vision::CalibratedCamera& calibration,
                 const std::vector<vision::TableObject>& models, const VisionObserverOptions& options = {});
  std::string name() const override { return "vision"; }
  /// Throws naming the first object of the scene without a learned model.
  void check(const task::Scene& scene) override;
  std::vector<ObservedObject> look(const task::Scene& scene) override;
  HeldObject held(const std::string& name, const ObservedObject& seen, const Eigen::Isometry3d& tcp_at_grasp,
                  const Eigen::Isometry3d& tcp_now) override;
  /// Frames grabbed so far.
  int frames() const { return frames_; }

 private:
  link::LinkClient& link_;
  vision::Camera& camera_;
  const vision::CalibratedCamera& calibration_;
  const std::vector<vision::TableObject>& models_;
  VisionObserverOptions options_;
  int frames_ = 0;
};

}  // namespace apprentice::task_robot
