#include "host/vision/table_object.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/files.h"
#include "host/vision/descriptors.h"
#include "host/vision/sift_verifier.h"

namespace apprentice::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

Eigen::Isometry3d baseFromObject(const TableObjectPose& p, double support_z_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.x_m, p.y_m, support_z_m);
  t.linear() = Eigen::AngleAxisd(p.theta_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

void checkInputs(const CalibratedCamera& cal, const cv::Mat& image, const std::string& what) {
  if (!cal.base_from_camera)
    throw Error("calibration '" + cal.name + "' has no base_from_camera: locate the camera first");
  if (image.empty()) throw Error(what + " is empty");
  if (image.type() != CV_8UC3) throw Error(what + " must be 8-bit colour (BGR)");
  if (image.cols != cal.width_px || image.rows != cal.height_px)
    throw Error(what + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " pixels, the calibration '" + cal.name + "' is for " + std::to_string(cal.width_px) + "x" +
                std::to_string(cal.height_px));
}

void checkSolid(const TableObjectSolid& s, const std::string& where) {
  auto ok = [](double v) { return std::isfinite(v) && v > 0 && v < 10; };
  if (!ok(s.x_m)) throw Error(where + ": size_m.x must be a positive length below 10 m");
  if (s.shape == TableObjectSolid::Shape::kBox && !ok(s.y_m))
    throw Error(where + ": size_m.y must be a positive length below 10 m");
  if (!ok(s.z_m)) throw Error(where + ": size_m.z must be a positive length below 10 m");
}

void checkPose(const TableObjectPose& p, const std::string& where) {
  if (!(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_deg)))
    throw Error(where + ": the known pose must be finite");
}

// The view's features: SIFT inside the (widened) differencing mask, each kept with the point
// of the solid its ray meets.
StoredView storedView(const CalibratedCamera& cal, const cv::Mat& image, const cv::Mat& mask,
                           const TableObjectPose& pose, const TableObjectSolid& solid, const std::string& name,
                           const TableLearningOptions& opt) {
  cv::Mat wide = mask;
  if (opt.mask_dilate_px > 0)
    cv::dilate(mask, wide, cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                                     cv::Size(2 * opt.mask_dilate_px + 1, 2 * opt.mask_dilate_px + 1)));
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  extractSift(image, wide, keypoints, descriptors);
  StoredView v;
  v.known_pose = pose;
  std::vector<int> rows;
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const auto p = surfacePointAtPixel(cal, keypoints[i].pt, solid, pose, opt);
    if (!p) continue;
    v.keypoints.push_back(keypoints[i]);
    v.object_points_m.push_back(*p);
    rows.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(rows.size()) < opt.min_features)
    throw Error("object '" + name + "': only " + std::to_string(rows.size()) + " of " +
                std::to_string(keypoints.size()) + " SIFT features of the view lie on the object at the stated pose (" +
                std::to_string(opt.min_features) +
                " needed): too little texture, or the pose or size given do not match the image");
  v.descriptors.create(static_cast<int>(rows.size()), descriptors.cols, CV_32F);
  for (size_t k = 0; k < rows.size(); ++k) descriptors.row(rows[k]).copyTo(v.descriptors.row(static_cast<int>(k)));
  return v;
}

}  // namespace

cv::Mat TableObject::allDescriptors() const {
  cv::Mat all;
  for (const auto& v : views)
    if (!v.descriptors.empty()) all.push_back(v.descriptors);
  return all;
}

std::vector<cv::Point3f> TableObject::allObjectPoints() const {
  std::vector<cv::Point3f> all;
  for (const auto& v : views) all.insert(all.end(), v.object_points_m.begin(), v.object_points_m.end());
  return all;
}

std::optional<cv::Point3f> surfacePointAtPixel(const CalibratedCamera& cal, cv::Point2d pixel,
                                               const TableObjectSolid& solid, const TableObjectPose& pose,
                                               const TableLearningOptions& opt) {
  if (!cal.base_from_camera) throw Error("calibration '" + cal.name + "' has no base_from_camera");
  // The ray through the pixel: from the camera centre through its point on the supporting
  // plane (pixelToPlane removes the distortion).
  const auto on_plane = pixelToPlane(cal, pixel, opt.support_z_m);
  if (!on_plane) return std::nullopt;
  const Eigen::Isometry3d object_from_base = baseFromObject(pose, opt.support_z_m).inverse();
  const Eigen::Vector3d o = object_from_base * cal.base_from_camera->translation();
  const Eigen::Vector3d d = (object_from_base.linear() * (*on_plane - cal.base_from_camera->translation())).normalized();
  const double h = solid.z_m;
  Eigen::Vector3d point, normal;
  double face_margin = 0;  // distance of the point to its face's edges
  if (solid.shape == TableObjectSolid::Shape::kBox) {
    // Slab method: the ray enters the box where the last of the three slabs is entered.
    const Eigen::Vector3d lo(-solid.x_m / 2, -solid.y_m / 2, 0), hi(solid.x_m / 2, solid.y_m / 2, h);
    double t_in = -1e300, t_out = 1e300;
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < lo[a] || o[a] > hi[a]) return std::nullopt;
        continue;
      }
      double t0 = (lo[a] - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_in) {
        t_in = t0;
        axis = a;
      }
      t_out = std::min(t_out, t1);
    }
    if (axis < 0 || t_in > t_out || t_in <= 0) return std::nullopt;
    point = o + t_in * d;
    normal = Eigen::Vector3d::Zero();
    normal[axis] = d[axis] < 0 ? 1 : -1;
    face_margin = 1e300;
    for (int a = 0; a < 3; ++a)
      if (a != axis) face_margin = std::min({face_margin, point[a] - lo[a], hi[a] - point[a]});
  } else {
    const double r = solid.x_m / 2;
    // The top cap first (the camera looks down), then the curved wrap.
    bool hit = false;
    if (d.z() < -1e-12) {
      const double t = (h - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      const double rho = std::hypot(p.x(), p.y());
      if (t > 0 && rho <= r) {
        point = p;
        normal = Eigen::Vector3d::UnitZ();
        face_margin = r - rho;
        hit = true;
      }
    }
    if (!hit) {
      const double a = d.x() * d.x() + d.y() * d.y();
      const double b = 2 * (o.x() * d.x() + o.y() * d.y());
      const double c = o.x() * o.x() + o.y() * o.y() - r * r;
      const double disc = b * b - 4 * a * c;
      if (a < 1e-12 || disc < 0) return std::nullopt;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const Eigen::Vector3d p = o + t * d;
      if (t <= 0 || p.z() < 0 || p.z() > h) return std::nullopt;
      point = p;
      normal = Eigen::Vector3d(p.x(), p.y(), 0) / r;
      face_margin = std::min(p.z(), h - p.z());
    }
  }
  if (face_margin < opt.edge_margin_m) return std::nullopt;
  if (-d.dot(normal) < opt.min_view_cosine) return std::nullopt;
  return cv::Point3f(static_cast<float>(point.x()), static_cast<float>(point.y()), static_cast<float>(point.z()));
}

TableObject learnTableObject(const CalibratedCamera& cal, const cv::Mat& background, const cv::Mat& image,
                             const TableObjectPose& pose, const TableObjectSolid& solid, const std::string& name,
                             const TableLearningOptions& opt) {
  if (name.empty()) throw Error("learnTableObject: the object needs a name");
  const std::string who = "object '" + name + "'";
  checkInputs(cal, background, who + ": the background image");
  checkInputs(cal, image, who + ": the image with the object");
  checkSolid(solid, who);
  checkPose(pose, who);
  const LearnedObjectImage seg = learnObjectFromDifference(background, image, opt.differencing);
  TableObject o;
  o.name = name;
  o.solid = solid;
  TrainOptions train;
  train.clusters = opt.clusters;
  train.seed = opt.seed;
  train.with_sift = false;  // the pose-annotated features live in the views
  o.appearance = trainObject(image, seg.mask, name, parseDescriptorSpec(opt.descriptor_method), train);
  o.views.push_back(storedView(cal, image, seg.mask, pose, solid, name, opt));
  return o;
}

void addTableObjectView(TableObject& o, const CalibratedCamera& cal, const cv::Mat& background, const cv::Mat& image,
                        const TableObjectPose& pose, const TableLearningOptions& opt) {
  const std::string who = "object '" + o.name + "'";
  checkInputs(cal, background, who + ": the background image");
  checkInputs(cal, image, who + ": the image with the object");
  checkPose(pose, who);
  const LearnedObjectImage seg = learnObjectFromDifference(background, image, opt.differencing);
  o.views.push_back(storedView(cal, image, seg.mask, pose, o.solid, o.name, opt));
}

// ---- the file --------------------------------------------------------------------------------

TableObjectModel toProto(const TableObject& o) {
  TableObjectModel m;
  m.set_name(o.name);
  m.set_shape(o.solid.shape == TableObjectSolid::Shape::kCylinder ? TableObjectModel::SHAPE_CYLINDER
                                                                   : TableObjectModel::SHAPE_BOX);
  m.mutable_size_m()->set_x(o.solid.x_m);
  m.mutable_size_m()->set_y(o.solid.y_m);
  m.mutable_size_m()->set_z(o.solid.z_m);
  *m.mutable_appearance() = toProto(o.appearance);
  for (const auto& v : o.views) {
    TableObjectView* mv = m.add_views();
    mv->mutable_known_pose()->set_x_m(v.known_pose.x_m);
    mv->mutable_known_pose()->set_y_m(v.known_pose.y_m);
    mv->mutable_known_pose()->set_theta_deg(v.known_pose.theta_deg);
    auto* s = mv->mutable_sift();
    s->set_descriptor_size(128);
    for (const auto& k : v.keypoints) {
      s->add_x_px(k.pt.x);
      s->add_y_px(k.pt.y);
      s->add_size_px(k.size);
      s->add_angle_deg(k.angle);
      s->add_response(k.response);
      s->add_octave(k.octave);
    }
    for (int r = 0; r < v.descriptors.rows; ++r)
      for (int c = 0; c < v.descriptors.cols; ++c) s->add_descriptors(v.descriptors.at<float>(r, c));
    for (const auto& p : v.object_points_m) {
      mv->add_object_x_m(p.x);
      mv->add_object_y_m(p.y);
      mv->add_object_z_m(p.z);
    }
  }
  return m;
}

TableObject fromProto(const TableObjectModel& m, const std::string& where) {
  TableObject o;
  if (m.name().empty()) throw Error(where + ": name is missing");
  o.name = m.name();
  const std::string w = where + ": object '" + m.name() + "'";
  if (m.shape() == TableObjectModel::SHAPE_BOX) o.solid.shape = TableObjectSolid::Shape::kBox;
  else if (m.shape() == TableObjectModel::SHAPE_CYLINDER) o.solid.shape = TableObjectSolid::Shape::kCylinder;
  else throw Error(w + ": shape " + std::to_string(m.shape()) + " is not a known shape");
  if (!m.has_size_m()) throw Error(w + ": size_m is missing");
  if (!m.size_m().has_x()) throw Error(w + ": size_m.x is missing");
  if (!m.size_m().has_z()) throw Error(w + ": size_m.z is missing");
  if (o.solid.shape == TableObjectSolid::Shape::kBox && !m.size_m().has_y())
    throw Error(w + ": size_m.y is missing");
  o.solid.x_m = m.size_m().x();
  o.solid.y_m = m.size_m().has_y() ? m.size_m().y() : 0.0;
  o.solid.z_m = m.size_m().z();
  checkSolid(o.solid, w);
  if (!m.has_appearance()) throw Error(w + ": appearance is missing");
  try {
    o.appearance = fromProto(m.appearance());
  } catch (const Error& e) {
    throw Error(w + ": appearance: " + e.what());
  }
  if (o.appearance.name != o.name) throw Error(w + ": appearance.name '" + o.appearance.name + "' differs from name");
  if (m.views_size() == 0) throw Error(w + ": views is empty (at least one stored view is needed)");
  for (int i = 0; i < m.views_size(); ++i) {
    const auto& mv = m.views(i);
    const std::string vw = w + ": views[" + std::to_string(i) + "]";
    if (!mv.has_known_pose()) throw Error(vw + ".known_pose is missing");
    const auto& kp = mv.known_pose();
    if (!kp.has_x_m()) throw Error(vw + ".known_pose.x_m is missing");
    if (!kp.has_y_m()) throw Error(vw + ".known_pose.y_m is missing");
    if (!kp.has_theta_deg()) throw Error(vw + ".known_pose.theta_deg is missing");
    StoredView v;
    v.known_pose = {kp.x_m(), kp.y_m(), kp.theta_deg()};
    checkPose(v.known_pose, vw);
    const auto& s = mv.sift();
    const int n = s.x_px_size();
    if (n == 0) throw Error(vw + ".sift has no features");
    if (s.y_px_size() != n || s.size_px_size() != n || s.angle_deg_size() != n || s.response_size() != n ||
        s.octave_size() != n)
      throw Error(vw + ".sift: the keypoint fields differ in length");
    if (s.descriptor_size() != 128 || s.descriptors_size() != n * 128)
      throw Error(vw + ".sift.descriptors must hold 128 values per keypoint (descriptor_size 128)");
    for (const auto* field : {&mv.object_x_m(), &mv.object_y_m(), &mv.object_z_m()})
      if (field->size() != n) {
        const char* fname = field == &mv.object_x_m() ? "object_x_m" : field == &mv.object_y_m() ? "object_y_m" : "object_z_m";
        throw Error(vw + "." + fname + " has " + std::to_string(field->size()) + " values for " + std::to_string(n) +
                    " features");
      }
    v.descriptors.create(n, 128, CV_32F);
    for (int k = 0; k < n * 128; ++k) {
      const float d = s.descriptors(k);
      if (!std::isfinite(d)) throw Error(vw + ".sift.descriptors holds a value that is not finite");
      v.descriptors.ptr<float>()[k] = d;
    }
    for (int k = 0; k < n; ++k) {
      v.keypoints.emplace_back(cv::Point2f(s.x_px(k), s.y_px(k)), s.size_px(k), s.angle_deg(k), s.response(k),
                               s.octave(k));
      const cv::Point3f p(mv.object_x_m(k), mv.object_y_m(k), mv.object_z_m(k));
      // A stored point must lie on (or within a millimetre of) the object's solid.
      const double reach = std::max(o.solid.x_m, o.solid.y_m) / 2 * std::sqrt(2.0) + 1e-3;
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) || std::abs(p.x) > reach ||
          std::abs(p.y) > reach || p.z < -1e-3 || p.z > o.solid.z_m + 1e-3)
        throw Error(vw + ": object point " + std::to_string(k) + " (object_x_m, object_y_m, object_z_m) lies off the object");
      v.object_points_m.push_back(p);
    }
    o.views.push_back(std::move(v));
  }
  return o;
}

void saveTableObject(const std::string& path, const TableObject& o) { writeProtoFile(path, toProto(o)); }

TableObject loadTableObject(const std::string& path) {
  TableObjectModel m;
  readProtoFile(path, m);
  return fromProto(m, path);
}

std::string tableObjectFileName(const std::string& name) { return name + ".table.pb"; }

std::vector<TableObject> loadTableObjects(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir + ": not a folder of table object models");
  std::vector<std::string> files;
  const std::string suffix = ".table.pb";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (e.is_regular_file() && f.size() > suffix.size() && f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0)
      files.push_back(e.path().string());
  }
  if (ec) throw Error(dir + ": cannot list the folder: " + ec.message());
  if (files.empty()) throw Error(dir + ": holds no table object models (*" + suffix + ")");
  std::sort(files.begin(), files.end());
  std::vector<TableObject> out;
  std::map<std::string, std::string> seen;
  for (const auto& f : files) {
    out.push_back(loadTableObject(f));
    auto [it, fresh] = seen.emplace(out.back().name, f);
    if (!fresh) throw Error(f + ": object '" + out.back().name + "' is also in " + it->second);
  }
  return out;
}

}  // namespace apprentice::vision
