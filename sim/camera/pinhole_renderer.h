// Simulated pinhole camera for the table scene: textured boxes and cylinders with
// poses, occlusion by a z-buffer, Lambertian shading under a named lighting condition, sensor
// blur and noise. OpenCV and Eigen only (no Simbody), so the robot simulator can feed it the
// poses of its bodies.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace apprentice::sim::camera {

/// Pinhole intrinsics (pixels) and pose. The camera frame is x right, y down, z forward.
struct PinholeCamera {
  double fx = 300, fy = 300, cx = 160, cy = 100;
  int width = 320, height = 200;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  /// A camera at eye_m looking at target_m with world z up.
  static PinholeCamera lookAt(const Eigen::Vector3d& eye_m, const Eigen::Vector3d& target_m, double fx, double fy,
                              int width, int height);
  /// Pixel of a world point; z_m (camera depth) returned through the pointer when given.
  Eigen::Vector2d project(const Eigen::Vector3d& p_world, double* z_m = nullptr) const;
};

enum class Shape { kBox, kCylinder };

/// One object as the renderer sees it. Box faces: front is the object's -y face, back +y,
/// sides +-x, top +z (texture up = +y). A cylinder (axis z, diameter size_m.x) wraps `front`
/// once around, its centre column facing -y; its caps take `top` (or the front's mean colour).
struct TexturedObject {
  std::string name;
  Shape shape = Shape::kBox;
  Eigen::Vector3d size_m{0.1, 0.05, 0.15};        ///< box extents; cylinder x = diameter, z = height
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();  ///< of the centre
  cv::Mat front, back, side, top;                 ///< 8-bit BGR; back/side/top default to front
};

/// A light: directional (direction of travel) or point (position), colour in RGB, 1 = white.
struct Light {
  enum class Type { kDirectional, kPoint } type = Type::kDirectional;
  Eigen::Vector3d vector_m{0, 0, -1};   ///< direction (directional) or position (point), world
  Eigen::Vector3d rgb{1, 1, 1};
  double range_m = 0.5;                 ///< point light: intensity 1 / (1 + (d / range)^2)
};

/// A lighting condition: ambient plus lights.
struct Lighting {
  std::string name;
  Eigen::Vector3d ambient_rgb{0.4, 0.4, 0.4};
  std::vector<Light> lights;
  /// Condition 0 of CODID (3.5.1): fluorescent ceiling lamp, white, from above.
  static Lighting ceilingFluorescent();
  /// Condition 1: a closer light bulb from the side, warm (about 2900 K) and falling off.
  static Lighting sideBulb();
};

/// The table top: the plane z = z_m, |x - center_x_m| <= half_x_m, |y - center_y_m| <=
/// half_y_m, tiled with a cloth texture; beyond it a backdrop colour.
struct Table {
  double half_x_m = 0.5, half_y_m = 0.4;
  double center_x_m = 0.0, center_y_m = 0.0, z_m = 0.0;
  cv::Mat cloth;                       ///< 8-bit BGR, tiled; empty = plain grey
  double cloth_m_per_px = 0.001;
  cv::Vec3b backdrop{90, 100, 110};    ///< BGR
  bool visible = true;                 ///< false renders objects on black (training images)
};

struct RenderScene {
  Table table;
  std::vector<TexturedObject> objects;
};

struct RenderOptions {
  double noise_sigma = 2.0;    ///< sensor noise, grey levels
  double blur_sigma_px = 0.5;  ///< optics
  uint64_t seed = 1;
  int cylinder_facets = 32;
  double exposure = 1.0;       ///< gain on the light reaching the sensor, before noise
  /// Radial lens distortion (OpenCV's model, x_d = x (1 + k1 r^2 + k2 r^4) in normalized
  /// coordinates): the image is rendered ideal, then warped.
  double k1 = 0.0, k2 = 0.0;
};

struct RenderOutput {
  cv::Mat bgr;            ///< CV_8UC3
  cv::Mat object_index;   ///< CV_16S: index into scene.objects, -1 = table or backdrop
  cv::Mat depth_m;        ///< CV_32F camera depth, +inf where nothing
};

/// Renders the scene. Throws std::invalid_argument on an empty image size or a missing
/// texture.
RenderOutput render(const RenderScene& scene, const PinholeCamera& camera, const Lighting& lighting,
                    const RenderOptions& options = {});

}  // namespace apprentice::sim::camera
