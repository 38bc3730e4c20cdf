// Calibrating the simulated robot's cameras the way a person calibrates a real one: a
// chessboard held up before the camera at a dozen distances, places and tilts (intrinsics),
// then laid flat on the table at a marked spot (the scene camera's pose in the base frame), or,
// for the wrist camera, left lying on the table while the arm looks at it from a dozen
// directions (hand-eye calibration: the camera's pose on the flange). The simulated person only
// shows the board; what the camera makes of it is the calibration code's, exactly as for a
// real camera, and the arm's poses are the host's forward kinematics of the joints the
// firmware reports.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "host/link/sim_client.h"
#include "host/robot/robot.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/chessboard.h"
#include "host/vision/hand_eye_calibration.h"
#include "proto/sim.pb.h"

namespace apprentice::robot {

/// The arm's posture out of the scene camera's view: home turned half round on its base.
Joints cameraClearJoints();
/// Home with the wrist turned so the tool, and the wrist camera, look straight up: clear space
/// before the wrist camera for a board held up to it (looking down it sees the table).
Joints wristFacingUpJoints();
/// `scene` with the arm at cameraClearJoints() when the scene does not say where it starts
/// (loading a scene puts the arm at its initial joints).
sim::Scene withArmOutOfView(sim::Scene scene);
/// `scene` without its objects.
sim::Scene withoutObjects(sim::Scene scene);

struct CameraSetupOptions {
  vision::ChessboardSpec board;  ///< the target (default 9 x 6 inner corners, 25 mm squares)
  int views = 12;                ///< poses the board is held at for the intrinsics
  /// Where the board lies on the table: its origin corner (board frame of chessboard.h) at
  /// (x, y) in the base frame, turned by theta about z. For the scene camera this spot is
  /// the known pose it is located from; for the wrist camera it is only where the arm looks
  /// (hand-eye calibration needs the board to stay put, not to be at a known place).
  double board_x_m = -0.60, board_y_m = -0.15, board_theta_rad = 0.0;
  vision::IntrinsicsOptions intrinsics;
  /// Wrist camera: flange poses the arm looks at the lying board from (4 to 40).
  int hand_eye_views = 14;
  /// Wrist camera: distance from the flange to the board's centre along the tool axis (m):
  /// the camera, which looks along that axis, then has the whole board in view.
  double hand_eye_distance_m = 0.42;
  /// Wrist camera: largest tilt of the tool axis from the vertical (deg).
  double hand_eye_max_tilt_deg = 32.0;
};

struct CameraSetupResult {
  /// Intrinsics; base_from_camera for a fixed camera, flange_from_camera for the wrist camera
  /// (calibrateWristCamera).
  vision::CalibratedCamera camera;
  int views_shown = 0;              ///< board poses held up
  int views_found = 0;              ///< of them, frames in which the whole board was found
  /// The wrist camera's hand-eye calibration, and the flange poses it looked from.
  std::optional<vision::HandEyeCalibration> hand_eye;
  int hand_eye_poses = 0;
};

/// Calibrates the simulator's camera `camera` ("scene": intrinsics and base_from_camera;
/// "wrist": intrinsics only, with the arm where it is: see calibrateWristCamera). Leaves no target in view. Throws apprentice::Error when the
/// simulator refuses, or the calibration does not converge or fit (vision's messages).
CameraSetupResult calibrateSimulatedCamera(link::SimClient& sim, const std::string& camera,
                                           const CameraSetupOptions& options = {});

/// What the wrist camera's hand-eye calibration did.
struct HandEyeSetupResult {
  vision::CalibratedCamera camera;   ///< the intrinsics given, with flange_from_camera set
  vision::HandEyeCalibration hand_eye;
  int poses = 0;                     ///< flange poses the arm went to (one frame each)
};

/// The flange poses (base_from_flange) from which the arm looks at a board whose printed
/// face's centre is at `board_centre` (base frame): the tool axis through the centre at
/// options.hand_eye_distance_m, tilted from the vertical by up to hand_eye_max_tilt_deg
/// towards directions spread round the board and turned about the tool axis by up to 40°
/// either way, so that the rotations between views have many different axes. The first looks
/// straight down. Throws apprentice::Error on options out of range.
std::vector<Eigen::Isometry3d> handEyeFlangePoses(const Eigen::Vector3d& board_centre,
                                                  const CameraSetupOptions& options);

/// Hand-eye calibration of the wrist camera (thesis 5.3.1 needs the camera's pose to turn a
/// pixel into a table point; on the wrist that pose is the arm's pose times the camera's
/// place on the flange): the board lies still on the table at options.board_*, the gripper
/// opens (the jaws to the sides of the view), and the arm moves the camera through
/// handEyeFlangePoses. At each pose, once the arm stands still, the joints are read from
/// the firmware's telemetry, base_from_flange is their forward kinematics (flangePose) and
/// one wrist frame is grabbed; vision::calibrateHandEye gives flange_from_camera. The arm
/// ends at its home posture, the board taken away. `intrinsics` is the wrist camera's
/// intrinsic calibration. Throws apprentice::Error when a pose cannot be reached (the
/// board lies out of the arm's reach), the board is found in too few frames, or the views
/// do not determine the pose (calibrateHandEye's messages, prefixed "camera 'wrist'").
HandEyeSetupResult calibrateWristOnFlange(link::LinkClient& link, link::SimClient& sim,
                                          const vision::CalibratedCamera& intrinsics,
                                          const CameraSetupOptions& options = {});

/// The wrist camera, whole: the arm at wristFacingUpJoints() for its intrinsics (the board
/// held up before it), then calibrateWristOnFlange with the board on the table at
/// options.board_*. Checks the options before the arm moves. Throws what those throw.
CameraSetupResult calibrateWristCamera(link::LinkClient& link, link::SimClient& sim,
                                       const CameraSetupOptions& options = {});

/// Calibrates the scene camera on `scene`'s table cleared of its objects, with the arm out of
/// view: loads that scene into the simulator first (as a person clears the table before
/// calibrating). Throws what calibrateSimulatedCamera throws.
vision::CalibratedCamera calibrateOnClearedTable(link::SimClient& sim, const sim::Scene& scene,
                                                 const CameraSetupOptions& options = {});

/// How far a calibration is from the simulator's true camera.
struct CalibrationError {
  double position_m = 0;     ///< camera centre, base frame (base_from_camera)
  double rotation_deg = 0;   ///< angle of the relative rotation
  double fx_ratio = 0, fy_ratio = 0;  ///< |f - f_true| / f_true
  double principal_point_px = 0;
  double flange_position_m = 0;    ///< camera centre on the flange (flange_from_camera)
  double flange_rotation_deg = 0;  ///< angle of the relative rotation on the flange
};
/// Compares with the true camera (a get_cameras answer; its pose in the base frame, for the
/// wrist camera where it is now). A calibration without base_from_camera is compared for its
/// intrinsics only (position and rotation left 0). With `base_from_flange_now` (the flange
/// when get_cameras answered) a calibration's flange_from_camera is compared with the true
/// one, inverse(base_from_flange_now) * the true base_from_camera.
CalibrationError compareWithTruth(const vision::CalibratedCamera& calibration, const sim::CameraSpec& truth,
                                  const std::optional<Eigen::Isometry3d>& base_from_flange_now = std::nullopt);

/// The simulator's true camera `name` (get_cameras); nullopt when the simulator refuses
/// ground truth or has no such camera.
std::optional<sim::CameraSpec> trueCamera(link::SimClient& sim, const std::string& name);

}  // namespace apprentice::robot
