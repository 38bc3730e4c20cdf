#include "host/teleop/teleop_view.h"

#include <algorithm>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::teleop {

namespace {

void polyline(cv::Mat& img, const std::vector<std::optional<cv::Point2d>>& px, const cv::Scalar& colour,
              int thickness, bool dashed = false) {
  for (size_t i = 1; i < px.size(); ++i) {
    if (!px[i - 1] || !px[i]) continue;
    if (!dashed) {
      cv::line(img, *px[i - 1], *px[i], colour, thickness, cv::LINE_AA);
      continue;
    }
    const cv::Point2d d = *px[i] - *px[i - 1];
    const double len = std::hypot(d.x, d.y);
    const int dashes = std::max(1, static_cast<int>(len / 8));
    for (int k = 0; k < dashes; k += 2)
      cv::line(img, *px[i - 1] + d * (double(k) / dashes), *px[i - 1] + d * (double(k + 1) / dashes), colour,
               thickness, cv::LINE_AA);
  }
}

bool samePath(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if ((a[i] - b[i]).norm() > 1e-6) return false;
  return true;
}

}  // namespace

std::vector<std::optional<cv::Point2d>> projectToImage(const vision::CalibratedCamera& camera,
                                                       const std::vector<Eigen::Vector3d>& points_m) {
  if (!camera.base_from_camera) throw Error("the scene camera's calibration has no pose in the base frame");
  const Eigen::Isometry3d camera_from_base = camera.base_from_camera->inverse();
  std::vector<std::optional<cv::Point2d>> out(points_m.size());
  std::vector<cv::Point3d> in;
  std::vector<size_t> index;
  for (size_t i = 0; i < points_m.size(); ++i) {
    const Eigen::Vector3d c = camera_from_base * points_m[i];
    if (!c.allFinite() || c.z() <= 1e-6) continue;
    in.emplace_back(c.x(), c.y(), c.z());
    index.push_back(i);
  }
  if (in.empty()) return out;
  std::vector<cv::Point2d> px;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera.cameraMatrix(), camera.distortion(), px);
  for (size_t k = 0; k < index.size(); ++k) out[index[k]] = px[k];
  return out;
}

cv::Mat drawTeleopView(const cv::Mat& frame, const vision::CalibratedCamera& camera, const ViewContent& c) {
  if (frame.empty() || frame.type() != CV_8UC3) throw Error("the teleoperation view needs an 8-bit BGR frame");
  cv::Mat view(frame.rows + kStatusPanelPx, frame.cols, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat img = view(cv::Rect(0, 0, frame.cols, frame.rows));
  frame.copyTo(img);

  if (c.followed_m.size() >= 2 && !samePath(c.followed_m, c.intended_m))
    polyline(img, projectToImage(camera, c.followed_m), kFollowedColour, 2, true);
  if (c.intended_m.size() >= 2) polyline(img, projectToImage(camera, c.intended_m), kIntendedColour, 2);
  if (c.trail_m.size() >= 2) polyline(img, projectToImage(camera, c.trail_m), kTrailColour, 2);
  if (c.target_m) {
    const auto t = projectToImage(camera, {*c.target_m});
    if (t[0]) cv::circle(img, *t[0], kToolRadiusPx + 5, kTargetColour, 2, cv::LINE_AA);
  }
  if (c.tool_m) {
    const Eigen::Vector3d shadow(c.tool_m->x(), c.tool_m->y(), 0.0);
    std::vector<Eigen::Vector3d> pts{*c.tool_m, shadow};
    if (c.fixture_direction) {
      pts.push_back(*c.tool_m - 0.1 * *c.fixture_direction);
      pts.push_back(*c.tool_m + 0.1 * *c.fixture_direction);
    }
    const auto px = projectToImage(camera, pts);
    if (px[0] && px[1]) {
      cv::line(img, *px[0], *px[1], cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      cv::drawMarker(img, *px[1], cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 9, 1);
    }
    if (c.fixture_direction && px[2] && px[3]) cv::line(img, *px[2], *px[3], kFixtureColour, 2, cv::LINE_AA);
    if (px[0]) {
      cv::circle(img, *px[0], kToolRadiusPx, kToolColour, cv::FILLED, cv::LINE_8);
      cv::circle(img, *px[0], kToolRadiusPx + 1, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
  }
  for (size_t i = 0; i < c.status.size() && i < 2; ++i)
    cv::putText(view, c.status[i], cv::Point(6, frame.rows + 17 + 20 * static_cast<int>(i)),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  return view;
}

}  // namespace apprentice::teleop
