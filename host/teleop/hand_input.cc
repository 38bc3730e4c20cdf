#include "host/teleop/hand_input.h"

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "common/error.h"

namespace apprentice::teleop {

namespace {

// Key codes of cv::waitKeyEx: the Qt backend gives Qt::Key values, the GTK backend X keysyms.
constexpr int kEsc = 27;
constexpr int kQtPageUp = 0x01000016, kQtPageDown = 0x01000017;
constexpr int kGtkPageUp = 0xff55, kGtkPageDown = 0xff56;

bool finite(const Eigen::Vector3d& p) { return p.allFinite(); }

std::string text(const Eigen::Vector3d& p) {
  char b[96];
  std::snprintf(b, sizeof(b), "(%.3f, %.3f, %.3f) m", p.x(), p.y(), p.z());
  return b;
}

}  // namespace

KeyAction keyAction(int key_code) {
  if (key_code < 0) return KeyAction::kNone;
  switch (key_code) {
    case 'w': case 'W': case kQtPageUp: case kGtkPageUp: return KeyAction::kUp;
    case 's': case 'S': case kQtPageDown: case kGtkPageDown: return KeyAction::kDown;
    case ' ': return KeyAction::kToggleHand;
    case 'q': case 'Q': case kEsc: return KeyAction::kQuit;
    default: return KeyAction::kNone;
  }
}

std::optional<Eigen::Vector3d> pixelOnPlane(const vision::CalibratedCamera& camera, const cv::Point2d& px,
                                            double z_m) {
  if (!camera.base_from_camera) throw Error("the scene camera's calibration has no pose in the base frame");
  std::vector<cv::Point2d> in{px}, out;
  cv::undistortPoints(in, out, camera.cameraMatrix(), camera.distortion());
  const Eigen::Isometry3d& T = *camera.base_from_camera;
  const Eigen::Vector3d origin = T.translation();
  const Eigen::Vector3d dir = T.linear() * Eigen::Vector3d(out[0].x, out[0].y, 1.0);
  if (std::abs(dir.z()) < 1e-9) return std::nullopt;
  const double s = (z_m - origin.z()) / dir.z();
  if (!(s > 0) || !std::isfinite(s)) return std::nullopt;
  return origin + s * dir;
}

HandInput::HandInput(const vision::CalibratedCamera& camera, const fixture::WorkspaceBox& ws,
                     const Eigen::Vector3d& tool_start_m, const Eigen::Vector3d& hand_start_m,
                     const HandInputOptions& o)
    : camera_(camera), tool_start_(tool_start_m), hand_start_(hand_start_m), target_(tool_start_m), followed_(tool_start_m), options_(o) {
  if (!camera.base_from_camera)
    throw Error("the scene camera's calibration has no pose in the base frame (calibrate it on the table)");
  if (!finite(tool_start_m) || !finite(hand_start_m)) throw Error("the tool's or the hand's start is not finite");
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; };
  if (!in(o.key_step_m, 0, 0.1) || !in(o.wheel_step_m, 0, 0.1))
    throw Error("the hand's key and wheel steps must be in (0, 0.1] m");
  if (!(o.workspace_margin_m >= 0 && o.workspace_margin_m <= 0.1))
    throw Error("the workspace margin must be in [0, 0.1] m");
  if (!(o.min_height_m >= 0 && o.min_height_m <= 0.5)) throw Error("the minimum height must be in [0, 0.5] m");
  if (!in(o.hand_speed_m_s, 0, 1)) throw Error("the hand's speed must be in (0, 1] m/s");
  lo_ = ws.min_m + Eigen::Vector3d::Constant(o.workspace_margin_m);
  hi_ = ws.max_m - Eigen::Vector3d::Constant(o.workspace_margin_m);
  lo_.z() = std::max(lo_.z(), o.min_height_m);
  if ((lo_.array() > hi_.array()).any()) throw Error("the workspace box is smaller than its margins");
  if ((tool_start_m.array() < lo_.array() - 1e-9).any() || (tool_start_m.array() > hi_.array() + 1e-9).any())
    throw Error("the tool starts at " + text(tool_start_m) + ", outside the workspace " + text(lo_) + " to " +
                text(hi_) + " (margins included)");
}

void HandInput::moveTo(Eigen::Vector3d t) {
  target_ = t.cwiseMax(lo_).cwiseMin(hi_);
}

void HandInput::advance(double dt_s) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) return;
  const Eigen::Vector3d d = target_ - followed_;
  const double most = options_.hand_speed_m_s * dt_s;
  followed_ = d.norm() <= most ? target_ : Eigen::Vector3d(followed_ + d * (most / d.norm()));
}

void HandInput::pointerAt(const cv::Point2d& px) {
  if (!std::isfinite(px.x) || !std::isfinite(px.y)) return;
  if (last_px_) {
    const auto a = pixelOnPlane(camera_, *last_px_, target_.z());
    const auto b = pixelOnPlane(camera_, px, target_.z());
    if (a && b) moveTo(target_ + (*b - *a));
  }
  last_px_ = px;
}

void HandInput::wheel(double notches) {
  if (!std::isfinite(notches)) return;
  moveTo(target_ + Eigen::Vector3d(0, 0, notches * options_.wheel_step_m));
}

KeyAction HandInput::key(int key_code) {
  const KeyAction a = keyAction(key_code);
  switch (a) {
    case KeyAction::kUp: moveTo(target_ + Eigen::Vector3d(0, 0, options_.key_step_m)); break;
    case KeyAction::kDown: moveTo(target_ - Eigen::Vector3d(0, 0, options_.key_step_m)); break;
    case KeyAction::kToggleHand:
      closed_ = !closed_;
      closures_ += closed_ ? 1 : 0;
      break;
    case KeyAction::kQuit: quit_ = true; break;
    case KeyAction::kNone: break;
  }
  return a;
}

std::array<Eigen::Vector3d, 4> HandInput::sensors_m() const {
  const Eigen::Vector3d h = hand_m();
  const auto& f = closed_ ? options_.shape.closed_m : options_.shape.open_m;
  return {h, h + f[0], h + f[1], h + f[2]};
}

}  // namespace apprentice::teleop
