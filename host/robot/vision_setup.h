// What the robot needs before it can see its objects (thesis 5.3.1, 6.3.1): the scene
// camera's calibration and the objects learned by the camera, from files (`camera
// calibrate`, `teach objects`) or made on the simulator now, the way a person would: the
// table cleared for the chessboard, then each object stood alone where the scene puts it.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "proto/sim.pb.h"

namespace apprentice::robot {

/// Where a run's object poses come from.
enum class Perception { kVision, kGroundTruth };
/// "vision", "ground-truth".
const char* perceptionName(Perception p);
/// The command line's --perception value; throws apprentice::Error naming --perception and
/// the value otherwise.
Perception parsePerception(const std::string& text);

/// What vision needs: the scene camera's calibration and the learned objects.
struct VisionSetup {
  vision::CalibratedCamera calibration;
  std::vector<vision::TableObject> models;
  /// Objects of the scene without a model: name, why (too little texture in view, not in
  /// the models folder).
  std::vector<std::pair<std::string, std::string>> not_learned;
};

/// Throws apprentice::Error naming the first of `names` that `setup` has no model of, and why.
void requireModels(const VisionSetup& setup, const std::vector<std::string>& names);

/// Where the calibration and the models come from: files, or, left empty, made on the
/// simulator now.
struct VisionSetupSources {
  std::string calibration_path;  ///< a calibration file; empty: calibrate on the cleared table
  std::string models_dir;        ///< a folder of NAME.table.pb; empty: teach the scene's objects
};

/// Throws apprentice::Error naming the option (--calibration, --models) when a given file or
/// folder cannot be read or is not what it should be; callers check before a simulator starts.
void checkVisionSetupSources(const VisionSetupSources& sources);

/// Calibrates the scene camera on `scene`'s cleared table and teaches each object of `scene`
/// standing where the scene puts it (the arm out of view), unless the sources give the
/// calibration or the models; when it calibrated or taught, it loads `scene` again at the
/// end (with both from files it changes nothing in the simulator). An object of `scene` that
/// cannot be learned or has no model in the folder is listed in not_learned (a run that needs
/// it calls requireModels). Throws apprentice::Error when the calibration fails or the files
/// cannot be read.
VisionSetup setUpVision(link::SimClient& sim, const sim::Scene& scene, const VisionSetupSources& sources = {});

/// The wrist camera's calibration (intrinsics and its place on the flange): the file at
/// `path` (camera calibrate --camera wrist), or, left empty, made now on `scene`'s table
/// cleared of its objects (calibrateWristCamera: the board lying where camera calibrate lays
/// it), `scene` loaded again afterwards. Throws apprentice::Error naming --wrist-calibration
/// when the file cannot be read or has no pose on the flange, and what calibrating throws.
vision::CalibratedCamera setUpWristCamera(link::LinkClient& link, link::SimClient& sim, const sim::Scene& scene,
                                          const std::string& path);
/// Checks a --wrist-calibration file before a simulator starts (nothing for an empty path).
void checkWristCalibrationFile(const std::string& path);

/// The run is over: a simulator started with --no-ground-truth serves its ground truth from
/// now on, for scoring the run (nothing the robot decides may come after it).
void revealGroundTruth(link::SimClient& sim);

}  // namespace apprentice::robot
