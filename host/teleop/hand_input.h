// What a person at the keyboard and mouse does to the teleoperated hand: the pointer's motion
// over the scene camera's image moves the hand in the table plane, the wheel and keys move it
// up and down, a key closes or opens it, a key ends the run. Window-independent: the window
// hands over pixels, wheel steps and key codes; this keeps the hand's target and the glove's
// four sensor positions that go to the simulated glove (sim request live_glove).
#pragma once
#include <array>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "host/fixture/scenario.h"
#include "host/vision/camera_calibration.h"

namespace apprentice::teleop {

/// What a key does.
enum class KeyAction { kNone, kUp, kDown, kToggleHand, kQuit };

/// The key bindings, for key codes as cv::waitKeyEx returns them (Qt and GTK backends):
/// w or PageUp up, s or PageDown down, space closes / opens the hand, q or Esc quits.
KeyAction keyAction(int key_code);

/// The point of the plane z = z_m (robot base frame) that the image pixel `px` shows: the
/// pixel undistorted with the calibration's intrinsics, its ray from the camera
/// (base_from_camera) cut with the plane. nullopt when the ray runs parallel to the plane or
/// meets it behind the camera. Throws apprentice::Error when the camera is not located
/// (no base_from_camera).
std::optional<Eigen::Vector3d> pixelOnPlane(const vision::CalibratedCamera& camera, const cv::Point2d& px, double z_m);

/// Where the fingertips are relative to the back of the hand (base frame axes, metres).
struct HandShape {
  /// Thumb, index and little fingertip, open hand: spread ahead of the back of the hand.
  std::array<Eigen::Vector3d, 3> open_m{Eigen::Vector3d(0.07, -0.06, -0.02), Eigen::Vector3d(0.12, 0.0, -0.01),
                                        Eigen::Vector3d(0.10, 0.05, -0.02)};
  /// The same, closed into a fist under the palm.
  std::array<Eigen::Vector3d, 3> closed_m{Eigen::Vector3d(0.05, -0.02, -0.05), Eigen::Vector3d(0.06, 0.0, -0.06),
                                          Eigen::Vector3d(0.05, 0.02, -0.06)};
};

/// Settings of HandInput.
struct HandInputOptions {
  double key_step_m = 0.01;    ///< up or down per key press
  double wheel_step_m = 0.01;  ///< up or down per wheel notch
  /// The tool target is kept this far inside the firmware's workspace box (m).
  double workspace_margin_m = 0.01;
  /// The tool target is kept at least this high above the table (z = 0), so the jaws
  /// (which reach 2 cm below the tool point) stay off it.
  double min_height_m = 0.03;
  /// The hand follows its target at most this fast (m/s), as a person's hand moves: below
  /// the firmware's teleoperation speed limit (teleop max 0.3 m/s), so the tool is not asked
  /// for more than it may do and ends where the hand asks.
  double hand_speed_m_s = 0.15;
  HandShape shape;
};

/// The person's hand. Teleoperation moves the tool by the hand's displacement (scale 1), so
/// the hand is kept as a target for the tool; the hand follows it (advance) at a bounded
/// speed: hand = hand_start + (followed - tool_start). The
/// pointer moves the target by the displacement, on the plane at the target's height, between
/// the table points under the previous and the current pointer pixel: the tool follows the
/// pointer's motion in the image. The first pointer position only sets the reference, so the
/// tool does not jump when the pointer enters the window.
class HandInput {
 public:
  /// `camera`: the scene camera's calibration, located (base_from_camera). `tool_start`: the
  /// tool where teleoperation starts, `hand_start`: the glove's back of hand then. Throws
  /// apprentice::Error when the camera is not located, a point is not finite, the tool start
  /// lies outside the workspace or an option is out of range (steps in (0, 0.1] m, margin
  /// in [0, 0.1] m, minimum height in [0, 0.5] m, hand speed in (0, 1] m/s).
  HandInput(const vision::CalibratedCamera& camera, const fixture::WorkspaceBox& workspace,
            const Eigen::Vector3d& tool_start_m, const Eigen::Vector3d& hand_start_m,
            const HandInputOptions& options = {});

  /// The pointer is at pixel px of the camera image.
  void pointerAt(const cv::Point2d& px);
  /// The pointer left the image: the next pointerAt only sets the reference again.
  void pointerLeft() { last_px_.reset(); }
  /// Wheel notches (positive: away from the person, which moves the hand up).
  void wheel(double notches);
  /// Applies a key; returns what it did.
  KeyAction key(int key_code);

  /// Moves the hand towards its target by at most hand_speed_m_s * dt_s (firmware time).
  void advance(double dt_s);

  /// The tool's target (base frame, m): where the person asks the tool to be.
  const Eigen::Vector3d& target_m() const { return target_; }
  /// Where the hand has got to towards it, as a tool position (base frame, m).
  const Eigen::Vector3d& followed_m() const { return followed_; }
  /// The back of the hand now.
  Eigen::Vector3d hand_m() const { return hand_start_ + (followed_ - tool_start_); }
  /// The four glove sensors now: back of the hand, thumb, index and little fingertip.
  std::array<Eigen::Vector3d, 4> sensors_m() const;
  bool closed() const { return closed_; }
  bool quit() const { return quit_; }
  /// Times the hand was closed.
  int closures() const { return closures_; }

 private:
  void moveTo(Eigen::Vector3d target);

  vision::CalibratedCamera camera_;
  Eigen::Vector3d lo_, hi_;
  Eigen::Vector3d tool_start_, hand_start_, target_, followed_;
  HandInputOptions options_;
  std::optional<cv::Point2d> last_px_;
  bool closed_ = false, quit_ = false;
  int closures_ = 0;
};

}  // namespace apprentice::teleop
