#include "sim/board/sim_cameras.h"

#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "sim/robot/pose_conversions.h"

namespace apprentice::sim {
namespace {

constexpr const char* kOpenCvSamples = "/usr/share/doc/opencv-doc/examples/data";
constexpr const char* kOpenCvPrefix = "opencv:";

/// The pose with its quaternion normalized; throws apprentice::Error, prefixed by `who`, on
/// a position that is not finite or a quaternion farther than 1e-3 from unit length.
Pose3 checkedPose(Pose3 p, const std::string& who) {
  const double qn = std::sqrt(p.qw() * p.qw() + p.qx() * p.qx() + p.qy() * p.qy() + p.qz() * p.qz());
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3 || !std::isfinite(p.position_m().x()) ||
      !std::isfinite(p.position_m().y()) || !std::isfinite(p.position_m().z()))
    throw Error(who + ": pose needs a finite position and a unit quaternion (norm " + std::to_string(qn) + ")");
  p.set_qw(p.qw() / qn);
  p.set_qx(p.qx() / qn);
  p.set_qy(p.qy() / qn);
  p.set_qz(p.qz() / qn);
  return p;
}

cv::Mat solid(const cv::Scalar& bgr) { return cv::Mat(8, 8, CV_8UC3, bgr); }

/// "#rrggbb" -> a plain texture; empty -> light grey.
cv::Mat colourTexture(const std::string& colour, const std::string& who) {
  if (colour.empty()) return solid(cv::Scalar(170, 170, 170));
  unsigned rgb = 0;
  char tail = 0;
  if (colour.size() != 7 || colour[0] != '#' || std::sscanf(colour.c_str() + 1, "%6x%c", &rgb, &tail) != 1)
    throw Error(who + ": color '" + colour + "' is not of the form #rrggbb");
  return solid(cv::Scalar(rgb & 0xff, (rgb >> 8) & 0xff, (rgb >> 16) & 0xff));
}

/// A camera spec built like PinholeCamera::lookAt: at eye, looking at target, world z up.
CameraSpec lookAtSpec(const std::string& name, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      double f_px) {
  const camera::PinholeCamera pc = camera::PinholeCamera::lookAt(eye, target, f_px, f_px, 640, 480);
  CameraSpec c;
  c.set_name(name);
  c.set_width(640);
  c.set_height(480);
  c.set_fx(f_px);
  c.set_fy(f_px);
  c.set_cx(319.5);
  c.set_cy(239.5);
  *c.mutable_pose() = poseOf(pc.world_from_camera);
  c.set_noise_sigma(2.0);
  c.set_blur_sigma_px(0.6);
  c.set_exposure(1.0);
  return c;
}

camera::PinholeCamera pinholeOf(const CameraSpec& c, const Eigen::Isometry3d& base_from_camera) {
  camera::PinholeCamera p;
  p.fx = c.fx();
  p.fy = c.fy();
  p.cx = c.cx();
  p.cy = c.cy();
  p.width = int(c.width());
  p.height = int(c.height());
  p.world_from_camera = base_from_camera;
  return p;
}

/// A chessboard of sx x sy squares with a one-square white margin, px pixels a square; the
/// bottom-left square (image row 0 is the board's +y edge) is black.
cv::Mat chessboard(int sx, int sy, int px) {
  cv::Mat m((sy + 2) * px, (sx + 2) * px, CV_8UC3, cv::Scalar(245, 245, 245));
  for (int j = 0; j < sy; ++j)  // j = rows from the bottom
    for (int i = 0; i < sx; ++i)
      if ((i + j) % 2 == 0) m(cv::Rect((i + 1) * px, (sy - j) * px, px, px)).setTo(cv::Scalar(20, 20, 20));
  return m;
}

}  // namespace

std::vector<CameraSpec> defaultCameras() {
  // Over the table in front of the arm, looking down at the workspace at about 60 degrees.
  CameraSpec scene = lookAtSpec("scene", {-0.45, -0.52, 0.85}, {-0.45, -0.05, 0.0}, 800.0);
  scene.set_k1(-0.06);
  scene.set_k2(0.02);
  // Beside the palm on the flange's +x side, looking along the tool axis at a point 0.35 m
  // out, so the jaws and what lies between them are in view.
  const Eigen::Vector3d eye(0.065, 0.0, 0.06), target(0.0, 0.0, 0.35);
  Eigen::Isometry3d flange_from_camera = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY();
  flange_from_camera.linear().col(0) = x;
  flange_from_camera.linear().col(1) = z.cross(x).normalized();
  flange_from_camera.linear().col(2) = z;
  flange_from_camera.translation() = eye;
  CameraSpec wrist = lookAtSpec("wrist", eye, target, 420.0);
  *wrist.mutable_pose() = poseOf(flange_from_camera);
  wrist.set_on_flange(true);
  wrist.set_blur_sigma_px(0.8);
  return {scene, wrist};
}

CameraSpec validateCamera(const CameraSpec& in) {
  CameraSpec c = in;
  const std::string who = "camera '" + c.name() + "'";
  if (c.name().empty()) throw Error("camera: a name is needed (\"scene\", \"wrist\", ...)");
  if (c.width() < 16 || c.width() > 4096 || c.height() < 16 || c.height() > 4096)
    throw Error(who + ": width and height must be 16 to 4096 pixels");
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(finite(c.fx()) && c.fx() > 0 && finite(c.fy()) && c.fy() > 0))
    throw Error(who + ": fx and fy must be positive pixels");
  if (!(finite(c.cx()) && c.cx() >= 0 && c.cx() <= c.width() && finite(c.cy()) && c.cy() >= 0 &&
        c.cy() <= c.height()))
    throw Error(who + ": the principal point (cx, cy) must lie inside the image");
  if (!(finite(c.k1()) && std::abs(c.k1()) < 1 && finite(c.k2()) && std::abs(c.k2()) < 1))
    throw Error(who + ": k1 and k2 must be finite and below 1 in magnitude");
  if (!(finite(c.noise_sigma()) && c.noise_sigma() >= 0 && finite(c.blur_sigma_px()) &&
        c.blur_sigma_px() >= 0 && c.blur_sigma_px() <= 10))
    throw Error(who + ": noise_sigma must be >= 0, blur_sigma_px 0 to 10");
  if (!(finite(c.exposure()) && c.exposure() >= 0 && c.exposure() <= 10))
    throw Error(who + ": exposure must be 0 to 10 (0 = 1)");
  if (c.exposure() == 0) c.set_exposure(1.0);
  *c.mutable_pose() = checkedPose(c.pose(), who);
  return c;
}

cv::Mat loadTexture(const std::string& source) {
  std::string path = source;
  if (source.rfind(kOpenCvPrefix, 0) == 0) {
    const std::string name = source.substr(std::string(kOpenCvPrefix).size());
    if (name.empty() || name.find('/') != std::string::npos)
      throw Error("texture '" + source + "': expected opencv:FILE, a file of " + kOpenCvSamples);
    path = std::string(kOpenCvSamples) + "/" + name;
  }
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty())
    throw Error("texture '" + source + "': " + path + " is missing or not an image" +
                (path != source ? " (OpenCV's samples come with Debian's opencv-doc)" : ""));
  return m;
}

SimCameras::SimCameras()
    : cameras_(defaultCameras()),
      link_colour_(solid(cv::Scalar(200, 196, 190))),
      gripper_colour_(solid(cv::Scalar(60, 60, 64))),
      glove_colour_(solid(cv::Scalar(120, 170, 215))) {}

void SimCameras::loadScene(const Scene& scene) {
  std::map<std::string, cv::Mat> loaded;
  auto texture = [&loaded](const std::string& source) {
    auto it = loaded.find(source);
    if (it == loaded.end()) it = loaded.emplace(source, loadTexture(source)).first;
    return it->second;
  };
  std::vector<camera::TexturedObject> objects;
  for (int i = 0; i < scene.objects_size(); ++i) {
    const SceneObject& o = scene.objects(i);
    const std::string who = "object '" + o.name() + "'";
    camera::TexturedObject t;
    t.name = o.name();
    t.shape = o.shape() == SceneObject::SHAPE_CYLINDER ? camera::Shape::kCylinder : camera::Shape::kBox;
    t.size_m = Eigen::Vector3d(o.size_m().x(), o.size_m().y(), o.size_m().z());
    try {
      t.front = o.texture().empty() ? colourTexture(o.color(), who) : texture(o.texture());
      if (!o.texture_top().empty()) t.top = texture(o.texture_top());
      else if (o.texture().empty()) t.top = t.front;
    } catch (const Error& e) {
      throw Error(who + ": " + e.what());
    }
    objects.push_back(std::move(t));
  }
  camera::Table table;
  table.half_x_m = scene.table().size_m().x() / 2;
  table.half_y_m = scene.table().size_m().y() / 2;
  table.center_x_m = scene.table().center_m().x();
  table.center_y_m = scene.table().center_m().y();
  table.z_m = scene.table().center_m().z();
  if (!scene.table().texture().empty()) table.cloth = texture(scene.table().texture());
  const double m_per_px = scene.table().texture_m_per_px();
  if (!(std::isfinite(m_per_px) && m_per_px >= 0)) throw Error("table: texture_m_per_px must be >= 0");
  if (m_per_px > 0) table.cloth_m_per_px = m_per_px;
  std::vector<CameraSpec> cameras;
  for (const CameraSpec& c : scene.cameras()) {
    cameras.push_back(validateCamera(c));
    for (size_t k = 0; k + 1 < cameras.size(); ++k)
      if (cameras[k].name() == c.name()) throw Error("camera '" + c.name() + "' is named twice");
  }
  if (cameras.empty()) cameras = defaultCameras();
  objects_ = std::move(objects);
  table_ = std::move(table);
  cameras_ = std::move(cameras);
  target_shown_ = false;
}

void SimCameras::showTarget(const CalibrationTarget& t) {
  if (t.squares_x() == 0 && t.squares_y() == 0) {
    target_shown_ = false;
    return;
  }
  if (t.squares_x() < 2 || t.squares_y() < 2 || t.squares_x() > 40 || t.squares_y() > 40)
    throw Error("calibration target: 2 to 40 squares each way");
  if (!(std::isfinite(t.square_m()) && t.square_m() > 0.001 && t.square_m() < 0.5))
    throw Error("calibration target: square_m must be 1 mm to 0.5 m");
  const Pose3 pose = checkedPose(t.pose(), "calibration target");
  if (!t.camera().empty()) find(t.camera());  // throws for an unknown camera
  const int sx = int(t.squares_x()), sy = int(t.squares_y());
  constexpr double kThickness_m = 0.002;
  target_ = camera::TexturedObject{};
  target_.name = "calibration-target";
  target_.size_m = Eigen::Vector3d((sx + 2) * t.square_m(), (sy + 2) * t.square_m(), kThickness_m);
  target_from_box_ = Eigen::Translation3d(0, 0, -kThickness_m / 2);
  target_pose_ = isometryOf(pose);
  target_camera_ = t.camera();
  target_.top = chessboard(sx, sy, 24);
  target_.front = solid(cv::Scalar(235, 235, 235));
  target_shown_ = true;
}

const CameraSpec& SimCameras::find(const std::string& name) const {
  for (const CameraSpec& c : cameras_)
    if (c.name() == name) return c;
  std::string names;
  for (const CameraSpec& c : cameras_) names += (names.empty() ? "" : ", ") + c.name();
  throw Error("no camera named '" + name + "' (this board has: " + names + ")");
}

Eigen::Isometry3d SimCameras::baseFromCamera(const CameraSpec& spec, const SimWorld& world) const {
  const Eigen::Isometry3d pose = isometryOf(spec.pose());
  return spec.on_flange() ? isometryOf(world.flangePose()) * pose : pose;
}

camera::RenderOutput SimCameras::render(const std::string& name, const SimWorld& world,
                                        const std::vector<VisualPart>& person) {
  const CameraSpec& spec = find(name);
  const Eigen::Isometry3d base_from_camera = baseFromCamera(spec, world);

  camera::RenderScene scene;
  scene.table = table_;
  const std::vector<ObjectPose> poses = world.objectPoses();
  for (size_t i = 0; i < objects_.size() && i < poses.size(); ++i) {
    camera::TexturedObject o = objects_[i];
    o.world_from_object = isometryOf(poses[i].pose());
    scene.objects.push_back(std::move(o));
  }
  for (const VisualPart& part : world.robotParts()) {
    camera::TexturedObject o;
    o.name = "robot";
    o.shape = part.shape == VisualPart::Shape::kBox ? camera::Shape::kBox : camera::Shape::kCylinder;
    o.size_m = Eigen::Vector3d(part.size_m[0], part.size_m[1], part.size_m[2]);
    o.world_from_object = isometryOf(part.pose);
    o.front = part.shape == VisualPart::Shape::kBox ? gripper_colour_ : link_colour_;
    scene.objects.push_back(std::move(o));
  }
  for (const VisualPart& part : person) {
    camera::TexturedObject o;
    o.name = "person";
    o.shape = part.shape == VisualPart::Shape::kBox ? camera::Shape::kBox : camera::Shape::kCylinder;
    o.size_m = Eigen::Vector3d(part.size_m[0], part.size_m[1], part.size_m[2]);
    o.world_from_object = isometryOf(part.pose);
    o.front = glove_colour_;
    scene.objects.push_back(std::move(o));
  }
  if (target_shown_) {
    camera::TexturedObject t = target_;
    const Eigen::Isometry3d base_from_target =
        target_camera_.empty() ? target_pose_ : baseFromCamera(find(target_camera_), world) * target_pose_;
    t.world_from_object = base_from_target * target_from_box_;
    scene.objects.push_back(std::move(t));
  }

  camera::RenderOptions options;
  options.noise_sigma = spec.noise_sigma();
  options.blur_sigma_px = spec.blur_sigma_px();
  options.exposure = spec.exposure();
  options.k1 = spec.k1();
  options.k2 = spec.k2();
  options.seed = ++frames_;
  options.cylinder_facets = 24;
  camera::RenderOutput out = camera::render(scene, pinholeOf(spec, base_from_camera),
                                            camera::Lighting::ceilingFluorescent(), options);
  // Only scene objects keep their index: the robot and the target read as background.
  const int n_objects = int(objects_.size());
  out.object_index.setTo(-1, out.object_index >= n_objects);
  return out;
}

CameraFrame SimCameras::grab(const std::string& name, const SimWorld& world, uint64_t time_us,
                             const std::vector<VisualPart>& person) {
  const camera::RenderOutput out = render(name, world, person);
  CameraFrame f;
  f.set_camera(name);
  f.set_width(uint32_t(out.bgr.cols));
  f.set_height(uint32_t(out.bgr.rows));
  f.set_encoding("bgr8");
  f.set_time_us(time_us);
  const cv::Mat bgr = out.bgr.isContinuous() ? out.bgr : out.bgr.clone();
  f.set_data(bgr.data, bgr.total() * bgr.elemSize());
  return f;
}

std::vector<CameraSpec> SimCameras::truth(const SimWorld& world) const {
  std::vector<CameraSpec> out = cameras_;
  for (CameraSpec& c : out) *c.mutable_pose() = poseOf(baseFromCamera(c, world));
  return out;
}

}  // namespace apprentice::sim
