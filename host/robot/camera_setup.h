// Calibrating the simulated robot's cameras the way a person calibrates a real one: a
// chessboard held up before the camera at a dozen distances, places and tilts (intrinsics),
// then laid flat on the table at a marked spot (the camera's pose in the base frame). The
// simulated person only shows the board; what the camera makes of it is the calibration code's,
// exactly as for a real camera.
#pragma once
#include <string>

#include <Eigen/Geometry>

#include "host/link/sim_client.h"
#include "host/robot/robot.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/chessboard.h"
#include "proto/sim.pb.h"

namespace apprentice::robot {

/// The arm's posture out of the scene camera's view: home turned half round on its base.
Joints cameraClearJoints();
/// `scene` with the arm at cameraClearJoints() when the scene does not say where it starts
/// (loading a scene puts the arm at its initial joints).
sim::Scene withArmOutOfView(sim::Scene scene);
/// `scene` without its objects.
sim::Scene withoutObjects(sim::Scene scene);

struct CameraSetupOptions {
  vision::ChessboardSpec board;  ///< the target (default 9 x 6 inner corners, 25 mm squares)
  int views = 12;                ///< poses the board is held at for the intrinsics
  /// Where the board lies on the table for the camera's pose: its origin corner (board frame
  /// of chessboard.h) at (x, y) in the base frame, turned by theta about z. Ignored for a
  /// camera on the flange (its pose comes from hand-eye calibration instead).
  double board_x_m = -0.60, board_y_m = -0.15, board_theta_rad = 0.0;
  vision::IntrinsicsOptions intrinsics;
};

struct CameraSetupResult {
  vision::CalibratedCamera camera;  ///< intrinsics; base_from_camera for a fixed camera
  int views_shown = 0;              ///< board poses held up
  int views_found = 0;              ///< of them, frames in which the whole board was found
};

/// Calibrates the simulator's camera `camera` ("scene": intrinsics and base_from_camera;
/// "wrist": intrinsics only). Leaves no target in view. Throws apprentice::Error when the
/// simulator refuses, or the calibration does not converge or fit (vision's messages).
CameraSetupResult calibrateSimulatedCamera(link::SimClient& sim, const std::string& camera,
                                           const CameraSetupOptions& options = {});

/// Calibrates the scene camera on `scene`'s table cleared of its objects, with the arm out of
/// view: loads that scene into the simulator first (as a person clears the table before
/// calibrating). Throws what calibrateSimulatedCamera throws.
vision::CalibratedCamera calibrateOnClearedTable(link::SimClient& sim, const sim::Scene& scene,
                                                 const CameraSetupOptions& options = {});

/// How far a calibration is from the simulator's true camera.
struct CalibrationError {
  double position_m = 0;     ///< camera centre
  double rotation_deg = 0;   ///< angle of the relative rotation
  double fx_ratio = 0, fy_ratio = 0;  ///< |f - f_true| / f_true
  double principal_point_px = 0;
};
/// Compares with the true camera (a get_cameras answer; its pose in the base frame). A
/// calibration without base_from_camera is compared for its intrinsics only (position and
/// rotation left 0).
CalibrationError compareWithTruth(const vision::CalibratedCamera& calibration, const sim::CameraSpec& truth);

}  // namespace apprentice::robot
