#include "host/vision/camera_calibration.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::vision {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string boardName(const ChessboardSpec& s) {
  return std::to_string(s.cols) + " x " + std::to_string(s.rows) + " chessboard";
}

// Throws unless t is a finite rigid transform (orthonormal rotation, determinant +1).
void checkRigid(const Eigen::Isometry3d& t, const std::string& what) {
  if (!t.matrix().allFinite()) throw Error(what + " has a number that is not finite");
  const Eigen::Matrix3d R = t.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw Error(what + " has a rotation part that is not a rotation (not orthonormal, or a mirror)");
}

void requireFinite(double v, const std::string& where, const char* field) {
  if (!std::isfinite(v)) throw Error(where + ": intrinsics." + field + " is not a finite number");
}

const Eigen::Isometry3d& requirePose(const CalibratedCamera& c, const char* what) {
  if (!c.base_from_camera)
    throw Error(std::string(what) + ": calibration" + (c.name.empty() ? "" : " of '" + c.name + "'") +
                " has no base_from_camera; locate the camera first");
  return *c.base_from_camera;
}

Eigen::Isometry3d fromRvecTvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = R(r, c);
    t.translation()(r) = tvec[r];
  }
  return t;
}

// ---- file message --------------------------------------------------------------------------

void poseToProto(const Eigen::Isometry3d& t, Pose3* p) {
  Eigen::Quaterniond q(t.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two equal quaternions, w >= 0
  p->mutable_position_m()->set_x(t.translation().x());
  p->mutable_position_m()->set_y(t.translation().y());
  p->mutable_position_m()->set_z(t.translation().z());
  p->set_qw(q.w());
  p->set_qx(q.x());
  p->set_qy(q.y());
  p->set_qz(q.z());
}

Eigen::Isometry3d poseFromProto(const Pose3& p, const std::string& where, const std::string& field) {
  auto missing = [&](const std::string& f) { return Error(where + ": " + field + "." + f + " is missing"); };
  auto value = [&](bool has, double v, const std::string& f) {
    if (!has) throw missing(f);
    if (!std::isfinite(v)) throw Error(where + ": " + field + "." + f + " is not a finite number");
    return v;
  };
  if (!p.has_position_m()) throw missing("position_m");
  const Vec3& v = p.position_m();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(value(v.has_x(), v.x(), "position_m.x"), value(v.has_y(), v.y(), "position_m.y"),
                                    value(v.has_z(), v.z(), "position_m.z"));
  Eigen::Quaterniond q(value(p.has_qw(), p.qw(), "qw"), value(p.has_qx(), p.qx(), "qx"),
                       value(p.has_qy(), p.qy(), "qy"), value(p.has_qz(), p.qz(), "qz"));
  // Hand-written files carry a few decimals; anything further from unit length is a mistake.
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw Error(where + ": " + field + " quaternion (qw, qx, qy, qz) has length " + num(q.norm()) +
                "; it must be a unit quaternion");
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

}  // namespace

cv::Matx33d CalibratedCamera::cameraMatrix() const { return {fx_px, 0, cx_px, 0, fy_px, cy_px, 0, 0, 1}; }

cv::Vec<double, 5> CalibratedCamera::distortion() const { return {k1, k2, p1, p2, k3}; }

void checkCalibration(const CalibratedCamera& c, const std::string& where) {
  if (c.width_px < 1 || c.width_px > 65535)
    throw Error(where + ": intrinsics.width_px " + std::to_string(c.width_px) + " is outside 1..65535");
  if (c.height_px < 1 || c.height_px > 65535)
    throw Error(where + ": intrinsics.height_px " + std::to_string(c.height_px) + " is outside 1..65535");
  const std::pair<const char*, double> numbers[] = {
      {"fx_px", c.fx_px}, {"fy_px", c.fy_px}, {"cx_px", c.cx_px}, {"cy_px", c.cy_px},
      {"k1", c.k1},       {"k2", c.k2},       {"p1", c.p1},       {"p2", c.p2},
      {"k3", c.k3},       {"rms_reprojection_px", c.rms_reprojection_px}};
  for (const auto& [field, v] : numbers) requireFinite(v, where, field);
  if (!(c.fx_px > 0)) throw Error(where + ": intrinsics.fx_px must be positive, got " + num(c.fx_px));
  if (!(c.fy_px > 0)) throw Error(where + ": intrinsics.fy_px must be positive, got " + num(c.fy_px));
  if (c.cx_px < 0 || c.cx_px > c.width_px)
    throw Error(where + ": intrinsics.cx_px " + num(c.cx_px) + " lies outside the image (0.." +
                std::to_string(c.width_px) + ")");
  if (c.cy_px < 0 || c.cy_px > c.height_px)
    throw Error(where + ": intrinsics.cy_px " + num(c.cy_px) + " lies outside the image (0.." +
                std::to_string(c.height_px) + ")");
  if (c.rms_reprojection_px < 0)
    throw Error(where + ": intrinsics.rms_reprojection_px must be >= 0, got " + num(c.rms_reprojection_px));
  if (c.views < 0) throw Error(where + ": intrinsics.views must be >= 0, got " + std::to_string(c.views));
  if (c.base_from_camera) checkRigid(*c.base_from_camera, where + ": base_from_camera");
  if (c.flange_from_camera) checkRigid(*c.flange_from_camera, where + ": flange_from_camera");
}

// ---- intrinsics ----------------------------------------------------------------------------

CalibratedCamera calibrateIntrinsics(const std::vector<cv::Mat>& images, const ChessboardSpec& spec,
                                     const IntrinsicsOptions& opt) {
  checkChessboardSpec(spec);
  if (images.empty()) throw Error("intrinsic calibration: no images");
  for (size_t i = 0; i < images.size(); ++i) {
    if (images[i].empty()) throw Error("intrinsic calibration: image " + std::to_string(i) + " is empty");
    if (images[i].size() != images[0].size())
      throw Error("intrinsic calibration: image " + std::to_string(i) + " is " + std::to_string(images[i].cols) +
                  "x" + std::to_string(images[i].rows) + " px but image 0 is " + std::to_string(images[0].cols) +
                  "x" + std::to_string(images[0].rows) + "; all images must come from one camera at one size");
  }
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<size_t> used;  // image index of each view
  std::string missing;
  for (size_t i = 0; i < images.size(); ++i) {
    auto corners = findChessboard(images[i], spec);
    if (corners) {
      image_points.push_back(std::move(*corners));
      used.push_back(i);
    } else {
      missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    }
  }
  if (used.size() < 3)
    throw Error("intrinsic calibration: the " + boardName(spec) + " was found in " + std::to_string(used.size()) +
                " of " + std::to_string(images.size()) + " images; at least 3 views are needed (not found in image" +
                (images.size() - used.size() == 1 ? " " : "s ") + missing + ")");
  const std::vector<std::vector<cv::Point3f>> object_points(used.size(), chessboardCorners(spec));

  cv::Mat K, D, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
  const int flags = opt.estimate_k3 ? 0 : cv::CALIB_FIX_K3;
  try {
    rms = cv::calibrateCamera(object_points, image_points, images[0].size(), K, D, rvecs, tvecs, std_intrinsics,
                              std_extrinsics, per_view, flags,
                              cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, DBL_EPSILON));
  } catch (const cv::Exception& e) {
    throw Error("intrinsic calibration did not converge: " + std::string(e.err));
  }
  if (!std::isfinite(rms) || !cv::checkRange(K) || !cv::checkRange(D))
    throw Error("intrinsic calibration did not converge: the result is not finite");

  CalibratedCamera c;
  c.width_px = images[0].cols;
  c.height_px = images[0].rows;
  c.fx_px = K.at<double>(0, 0);
  c.fy_px = K.at<double>(1, 1);
  c.cx_px = K.at<double>(0, 2);
  c.cy_px = K.at<double>(1, 2);
  const double* d = D.ptr<double>();
  c.k1 = d[0];
  c.k2 = d[1];
  c.p1 = d[2];
  c.p2 = d[3];
  c.k3 = D.total() > 4 ? d[4] : 0.0;
  c.rms_reprojection_px = rms;
  c.views = int(used.size());

  if (rms > opt.max_rms_px) {
    int worst = 0;
    for (int v = 1; v < per_view.rows; ++v)
      if (per_view.at<double>(v) > per_view.at<double>(worst)) worst = v;
    throw Error("intrinsic calibration: RMS reprojection error " + num(rms) + " px is above the limit of " +
                num(opt.max_rms_px) + " px; the worst view is image " + std::to_string(used[size_t(worst)]) + " (" +
                num(per_view.at<double>(worst)) + " px): blurred, or the board is not flat?");
  }
  checkCalibration(c, "intrinsic calibration did not converge");
  // Boards that all face the camera the same way (parallel planes, Zhang 2000) do not
  // separate the focal length from the distance: the fit then lands anywhere, often with a
  // small RMS and small standard deviations. Their normals must differ.
  double widest_deg = 0;
  for (size_t a = 0; a < rvecs.size(); ++a)
    for (size_t b = a + 1; b < rvecs.size(); ++b) {
      cv::Matx33d Ra, Rb;
      cv::Rodrigues(rvecs[a], Ra);
      cv::Rodrigues(rvecs[b], Rb);
      const cv::Vec3d na(Ra(0, 2), Ra(1, 2), Ra(2, 2)), nb(Rb(0, 2), Rb(1, 2), Rb(2, 2));
      widest_deg = std::max(widest_deg, std::acos(std::clamp(na.dot(nb), -1.0, 1.0)) * 180 / M_PI);
    }
  if (widest_deg < opt.min_tilt_spread_deg)
    throw Error("intrinsic calibration: the board faces the camera the same way in every view (the views' board "
                "orientations differ by at most " + num(widest_deg) + "°, at least " + num(opt.min_tilt_spread_deg) +
                "° needed); add views with the board tilted by 20-45° in different directions");
  // OpenCV's standard deviations come in the order fx, fy, cx, cy, k1, ...
  const double std_fx = std_intrinsics.at<double>(0), std_fy = std_intrinsics.at<double>(1);
  if (!(std_fx <= opt.max_focal_std_ratio * c.fx_px) || !(std_fy <= opt.max_focal_std_ratio * c.fy_px))
    throw Error("intrinsic calibration: the views leave the focal length uncertain (fx " + num(c.fx_px) + " +- " +
                num(std_fx) + " px, fy " + num(c.fy_px) + " +- " + num(std_fy) +
                " px); add views with the board tilted by 20-45° in different directions");
  return c;
}

// ---- extrinsics ----------------------------------------------------------------------------

Eigen::Isometry3d boardPoseFromCorners(const CalibratedCamera& c, const std::vector<cv::Point2f>& corners,
                                       const ChessboardSpec& spec, const LocateOptions& opt) {
  checkCalibration(c, "calibration" + (c.name.empty() ? std::string() : " of '" + c.name + "'"));
  const std::vector<cv::Point3f> board = chessboardCorners(spec);
  if (corners.size() != board.size())
    throw Error("board pose: " + std::to_string(corners.size()) + " corners given for a " + boardName(spec) +
                " with " + std::to_string(board.size()));
  const cv::Matx33d K = c.cameraMatrix();
  const cv::Vec<double, 5> D = c.distortion();
  cv::Vec3d rvec, tvec;
  // IPPE is made for planar targets and needs no starting guess; LM then polishes it.
  if (!cv::solvePnP(board, corners, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE))
    throw Error("board pose: solvePnP found no pose for the " + boardName(spec));
  cv::solvePnPRefineLM(board, corners, K, D, rvec, tvec);
  std::vector<cv::Point2f> reprojected;
  cv::projectPoints(board, rvec, tvec, K, D, reprojected);
  double sum = 0;
  for (size_t i = 0; i < board.size(); ++i) {
    const cv::Point2f e = reprojected[i] - corners[i];
    sum += e.dot(e);
  }
  const double rms = std::sqrt(sum / double(board.size()));
  if (!(rms <= opt.max_rms_px))
    throw Error("board pose: the " + boardName(spec) + "'s corners reproject with RMS " + num(rms) +
                " px, above the limit of " + num(opt.max_rms_px) +
                " px; do the intrinsics belong to this camera, and is the board flat?");
  const Eigen::Isometry3d camera_from_board = fromRvecTvec(rvec, tvec);
  if (!camera_from_board.matrix().allFinite() || !(tvec[2] > 0))
    throw Error("board pose: no valid pose for the " + boardName(spec));
  return camera_from_board;
}

Eigen::Isometry3d locateBoard(const CalibratedCamera& c, const cv::Mat& image, const ChessboardSpec& spec,
                              const LocateOptions& opt) {
  checkCalibration(c, "calibration" + (c.name.empty() ? std::string() : " of '" + c.name + "'"));
  if (image.empty()) throw Error("board pose: the image is empty");
  if (image.cols != c.width_px || image.rows != c.height_px)
    throw Error("board pose: the image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " px but the calibration is for " + std::to_string(c.width_px) + "x" + std::to_string(c.height_px));
  const auto corners = findChessboard(image, spec);
  if (!corners) throw Error("board pose: no " + boardName(spec) + " found in the image (is all of it in view?)");
  return boardPoseFromCorners(c, *corners, spec, opt);
}

CalibratedCamera locateCamera(const CalibratedCamera& c, const cv::Mat& image, const ChessboardSpec& spec,
                              const Eigen::Isometry3d& base_from_board, const LocateOptions& opt) {
  checkRigid(base_from_board, "locate camera: base_from_board");
  const Eigen::Isometry3d camera_from_board = locateBoard(c, image, spec, opt);
  CalibratedCamera out = c;
  out.base_from_camera = base_from_board * camera_from_board.inverse();
  return out;
}

CalibratedCamera cameraAtFlangePose(const CalibratedCamera& c, const Eigen::Isometry3d& base_from_flange) {
  if (!c.flange_from_camera)
    throw Error("calibration" + (c.name.empty() ? std::string() : " of '" + c.name + "'") +
                " has no flange_from_camera; it is not a hand camera (calibrate it hand-eye first)");
  checkRigid(base_from_flange, "base_from_flange");
  CalibratedCamera out = c;
  out.base_from_camera = base_from_flange * *c.flange_from_camera;
  return out;
}

// ---- pixels and points ---------------------------------------------------------------------

std::optional<Eigen::Vector3d> pixelToPlane(const CalibratedCamera& c, cv::Point2d pixel, double plane_z_m) {
  const Eigen::Isometry3d& base_from_camera = requirePose(c, "pixelToPlane");
  if (!std::isfinite(pixel.x) || !std::isfinite(pixel.y) || !std::isfinite(plane_z_m))
    throw Error("pixelToPlane: pixel (" + num(pixel.x) + ", " + num(pixel.y) + ") or plane z " + num(plane_z_m) +
                " is not finite");
  // Normalized image coordinates (x/z, y/z) of the ray, distortion removed.
  cv::Point2d n((pixel.x - c.cx_px) / c.fx_px, (pixel.y - c.cy_px) / c.fy_px);
  if (c.k1 != 0 || c.k2 != 0 || c.p1 != 0 || c.p2 != 0 || c.k3 != 0) {
    std::vector<cv::Point2d> in{pixel}, out;
    cv::undistortPoints(in, out, c.cameraMatrix(), c.distortion(), cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10));
    n = out[0];
  }
  const Eigen::Vector3d origin = base_from_camera.translation();
  const Eigen::Vector3d dir = base_from_camera.linear() * Eigen::Vector3d(n.x, n.y, 1.0);
  if (std::abs(dir.z()) < 1e-12 * dir.norm()) return std::nullopt;  // parallel to the plane
  const double lambda = (plane_z_m - origin.z()) / dir.z();
  if (!(lambda > 0)) return std::nullopt;  // the plane is behind the camera along this ray
  return Eigen::Vector3d(origin + lambda * dir);
}

std::optional<cv::Point2d> projectToPixel(const CalibratedCamera& c, const Eigen::Vector3d& base_point_m) {
  const Eigen::Isometry3d& base_from_camera = requirePose(c, "projectToPixel");
  if (!base_point_m.allFinite()) throw Error("projectToPixel: the point is not finite");
  const Eigen::Vector3d p = base_from_camera.inverse() * base_point_m;
  if (!(p.z() > 0)) return std::nullopt;
  // OpenCV's model (cv::projectPoints): radial and tangential distortion of (x/z, y/z).
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const double xd = x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y;
  return cv::Point2d(c.fx_px * xd + c.cx_px, c.fy_px * yd + c.cy_px);
}

// ---- files ---------------------------------------------------------------------------------

CameraCalibration toProto(const CalibratedCamera& c) {
  CameraCalibration m;
  m.set_name(c.name);
  IntrinsicCalibration* in = m.mutable_intrinsics();
  in->set_width_px(uint32_t(std::max(0, c.width_px)));
  in->set_height_px(uint32_t(std::max(0, c.height_px)));
  in->set_fx_px(c.fx_px);
  in->set_fy_px(c.fy_px);
  in->set_cx_px(c.cx_px);
  in->set_cy_px(c.cy_px);
  in->set_k1(c.k1);
  in->set_k2(c.k2);
  in->set_p1(c.p1);
  in->set_p2(c.p2);
  in->set_k3(c.k3);
  in->set_rms_reprojection_px(c.rms_reprojection_px);
  in->set_views(uint32_t(std::max(0, c.views)));
  if (c.base_from_camera) poseToProto(*c.base_from_camera, m.mutable_base_from_camera());
  if (c.flange_from_camera) poseToProto(*c.flange_from_camera, m.mutable_flange_from_camera());
  return m;
}

CalibratedCamera fromProto(const CameraCalibration& m, const std::string& where) {
  if (!m.has_intrinsics()) throw Error(where + ": intrinsics is missing");
  const IntrinsicCalibration& in = m.intrinsics();
  auto required = [&](bool has, const char* field) {
    if (!has) throw Error(where + ": intrinsics." + field + " is missing");
  };
  required(in.has_width_px(), "width_px");
  required(in.has_height_px(), "height_px");
  required(in.has_fx_px(), "fx_px");
  required(in.has_fy_px(), "fy_px");
  required(in.has_cx_px(), "cx_px");
  required(in.has_cy_px(), "cy_px");
  if (in.width_px() > 65535)
    throw Error(where + ": intrinsics.width_px " + std::to_string(in.width_px()) + " is outside 1..65535");
  if (in.height_px() > 65535)
    throw Error(where + ": intrinsics.height_px " + std::to_string(in.height_px()) + " is outside 1..65535");
  if (in.views() > 1000000)
    throw Error(where + ": intrinsics.views " + std::to_string(in.views()) + " is implausibly many");
  CalibratedCamera c;
  c.name = m.name();
  c.width_px = int(in.width_px());
  c.height_px = int(in.height_px());
  c.fx_px = in.fx_px();
  c.fy_px = in.fy_px();
  c.cx_px = in.cx_px();
  c.cy_px = in.cy_px();
  c.k1 = in.k1();
  c.k2 = in.k2();
  c.p1 = in.p1();
  c.p2 = in.p2();
  c.k3 = in.k3();
  c.rms_reprojection_px = in.rms_reprojection_px();
  c.views = int(in.views());
  if (m.has_base_from_camera()) c.base_from_camera = poseFromProto(m.base_from_camera(), where, "base_from_camera");
  if (m.has_flange_from_camera())
    c.flange_from_camera = poseFromProto(m.flange_from_camera(), where, "flange_from_camera");
  checkCalibration(c, where);
  return c;
}

void saveCalibration(const std::string& path, const CalibratedCamera& c) {
  checkCalibration(c, path);
  writeJsonFile(path, toProto(c));
}

CalibratedCamera loadCalibration(const std::string& path) {
  CameraCalibration m;
  readJsonFile(path, m);
  return fromProto(m, path);
}

}  // namespace apprentice::vision
