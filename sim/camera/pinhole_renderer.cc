#include "sim/camera/pinhole_renderer.h"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace apprentice::sim::camera {
namespace {

struct Canvas {
  cv::Mat color;   // CV_32FC3, BGR on [0, 255]
  cv::Mat depth;   // CV_32F
  cv::Mat index;   // CV_16S
};

cv::Vec3f toBgr(const Eigen::Vector3d& rgb) { return {float(rgb.z()), float(rgb.y()), float(rgb.x())}; }

// Lambertian shade of a surface point with world normal n (BGR gains).
cv::Vec3f shade(const Lighting& L, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  Eigen::Vector3d s = L.ambient_rgb;
  for (const auto& l : L.lights) {
    if (l.type == Light::Type::kDirectional) {
      s += std::max(0.0, n.dot(-l.vector_m.normalized())) * l.rgb;
    } else {
      Eigen::Vector3d d = l.vector_m - p;
      const double r = d.norm();
      if (r < 1e-9) continue;
      s += std::max(0.0, n.dot(d / r)) / (1.0 + (r / l.range_m) * (r / l.range_m)) * l.rgb;
    }
  }
  return toBgr(s);
}

class Rasterizer {
 public:
  Rasterizer(const PinholeCamera& cam, const Lighting& light, Canvas& c) : cam_(cam), light_(light), c_(c) {
    camera_from_world_ = cam.world_from_camera.inverse();
  }

  // A planar convex polygon with world corners; texture quad src (in texel edges: 0 .. cols,
  // 0 .. rows) when textured (4 corners), else a flat colour.
  void polygon(const std::vector<Eigen::Vector3d>& w, const cv::Mat* tex, const std::vector<cv::Point2f>& src,
               cv::Vec3f flat, int index) {
    const Eigen::Vector3d centre = [&] { Eigen::Vector3d s = Eigen::Vector3d::Zero(); for (auto& p : w) s += p; return Eigen::Vector3d(s / w.size()); }();
    Eigen::Vector3d n = (w[1] - w[0]).cross(w[2] - w[1]);
    if (n.norm() < 1e-12) return;
    n.normalize();
    // Corners run clockwise seen from outside, so outward = -(e1 x e2): flip.
    n = -n;
    const Eigen::Vector3d eye = cam_.world_from_camera.translation();
    if (n.dot(eye - centre) <= 0) return;  // back-face culling
    std::vector<cv::Point2f> img;
    std::vector<cv::Point> ipoly;
    for (const auto& p : w) {
      double z;
      Eigen::Vector2d uv = cam_.project(p, &z);
      if (z < 0.02) return;  // behind or at the camera: not in our table scenes
      img.emplace_back(float(uv.x()), float(uv.y()));
      ipoly.emplace_back(int(std::lround(uv.x() * 16)), int(std::lround(uv.y() * 16)));
    }
    cv::Rect bb = cv::boundingRect(img) & cv::Rect(0, 0, cam_.width, cam_.height);
    bb.width = std::min(bb.width + 2, cam_.width - bb.x);
    bb.height = std::min(bb.height + 2, cam_.height - bb.y);
    if (bb.area() <= 0) return;
    cv::Mat mask(bb.size(), CV_8U, cv::Scalar(0));
    for (auto& q : ipoly) q -= cv::Point(bb.x * 16, bb.y * 16);
    cv::fillConvexPoly(mask, ipoly, cv::Scalar(255), cv::LINE_8, 4);
    cv::Mat patch;
    if (tex) {
      // Pre-shrink a texture much larger than its image so bilinear warping does not alias.
      double src_len = 0, img_len = 0;
      for (int i = 0; i < 4; ++i) {
        src_len = std::max<double>(src_len, cv::norm(src[i] - src[(i + 1) % 4]));
        img_len = std::max<double>(img_len, cv::norm(img[i] - img[(i + 1) % 4]));
      }
      double f = std::min(1.0, 1.5 * img_len / std::max(1.0, src_len));
      const cv::Mat& t = shrunk(*tex, f);
      const double fx = double(t.cols) / tex->cols, fy = double(t.rows) / tex->rows;
      std::vector<cv::Point2f> s2, d2;
      // src runs over texel edges (0 .. cols); warpPerspective's pixels are texel centres.
      for (int i = 0; i < 4; ++i) {
        s2.emplace_back(float(src[i].x * fx - 0.5), float(src[i].y * fy - 0.5));
        d2.emplace_back(img[i].x - bb.x, img[i].y - bb.y);
      }
      cv::Mat H = cv::getPerspectiveTransform(s2, d2);
      cv::warpPerspective(t, patch, H, bb.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    }
    const cv::Vec3f gain = shade(light_, centre, n);
    // Camera-frame plane n_c . X = d; depth of pixel (u, v) is d / (n_c . ray).
    const Eigen::Vector3d nc = camera_from_world_.linear() * n;
    const double d = nc.dot(camera_from_world_ * w[0]);
    for (int y = 0; y < bb.height; ++y) {
      const uint8_t* m = mask.ptr<uint8_t>(y);
      const int v = bb.y + y;
      float* dep = c_.depth.ptr<float>(v);
      cv::Vec3f* col = c_.color.ptr<cv::Vec3f>(v);
      int16_t* idx = c_.index.ptr<int16_t>(v);
      for (int x = 0; x < bb.width; ++x) {
        if (!m[x]) continue;
        const int u = bb.x + x;
        const double den = nc.x() * (u - cam_.cx) / cam_.fx + nc.y() * (v - cam_.cy) / cam_.fy + nc.z();
        if (std::abs(den) < 1e-12) continue;
        const float z = float(d / den);
        if (!(z > 0) || z >= dep[u]) continue;
        dep[u] = z;
        cv::Vec3f base = tex ? cv::Vec3f(patch.at<cv::Vec3b>(y, x)) : flat;
        col[u] = cv::Vec3f(base[0] * gain[0], base[1] * gain[1], base[2] * gain[2]);
        idx[u] = int16_t(index);
      }
    }
  }

 private:
  const cv::Mat& shrunk(const cv::Mat& t, double f) {
    const int q = std::max(1, int(std::lround(f * 20)));  // 5 % steps
    auto key = std::make_pair(static_cast<const void*>(t.data), q);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    cv::Mat out;
    if (q >= 20) out = t;
    else cv::resize(t, out, cv::Size(std::max(2, int(t.cols * q / 20.0)), std::max(2, int(t.rows * q / 20.0))), 0, 0, cv::INTER_AREA);
    return cache_.emplace(key, out).first->second;
  }

  const PinholeCamera& cam_;
  const Lighting& light_;
  Canvas& c_;
  Eigen::Isometry3d camera_from_world_;
  std::map<std::pair<const void*, int>, cv::Mat> cache_;
};

std::vector<cv::Point2f> fullQuad(const cv::Mat& t) {
  const float w = float(t.cols), h = float(t.rows);
  return {{0, 0}, {w, 0}, {w, h}, {0, h}};
}

void renderBox(Rasterizer& r, const TexturedObject& o, int index) {
  const Eigen::Vector3d h = o.size_m / 2;
  auto P = [&](double x, double y, double z) { return Eigen::Vector3d(o.world_from_object * Eigen::Vector3d(x * h.x(), y * h.y(), z * h.z())); };
  const cv::Mat& front = o.front;
  const cv::Mat& back = o.back.empty() ? front : o.back;
  const cv::Mat& side = o.side.empty() ? front : o.side;
  const cv::Mat& top = o.top.empty() ? front : o.top;
  // Corners TL, TR, BR, BL seen from outside the face (clockwise from outside).
  r.polygon({P(-1, -1, 1), P(1, -1, 1), P(1, -1, -1), P(-1, -1, -1)}, &front, fullQuad(front), {}, index);
  r.polygon({P(1, 1, 1), P(-1, 1, 1), P(-1, 1, -1), P(1, 1, -1)}, &back, fullQuad(back), {}, index);
  r.polygon({P(1, -1, 1), P(1, 1, 1), P(1, 1, -1), P(1, -1, -1)}, &side, fullQuad(side), {}, index);
  r.polygon({P(-1, 1, 1), P(-1, -1, 1), P(-1, -1, -1), P(-1, 1, -1)}, &side, fullQuad(side), {}, index);
  r.polygon({P(-1, 1, 1), P(1, 1, 1), P(1, -1, 1), P(-1, -1, 1)}, &top, fullQuad(top), {}, index);
  r.polygon({P(-1, -1, -1), P(1, -1, -1), P(1, 1, -1), P(-1, 1, -1)}, &top, fullQuad(top), {}, index);
}

void renderCylinder(Rasterizer& r, const TexturedObject& o, int index, int facets) {
  const double rad = o.size_m.x() / 2, hz = o.size_m.z() / 2;
  const cv::Mat& t = o.front;
  const double phi0 = -M_PI / 2 - M_PI;  // texture centre column faces -y
  auto P = [&](double phi, double z) { return Eigen::Vector3d(o.world_from_object * Eigen::Vector3d(rad * std::cos(phi), rad * std::sin(phi), z)); };
  std::vector<Eigen::Vector3d> botc;
  for (int k = 0; k < facets; ++k) {
    const double a0 = phi0 + 2 * M_PI * k / facets, a1 = phi0 + 2 * M_PI * (k + 1) / facets;
    const float u0 = float(t.cols * double(k) / facets), u1 = float(t.cols * double(k + 1) / facets);
    const float th = float(t.rows);
    r.polygon({P(a0, hz), P(a1, hz), P(a1, -hz), P(a0, -hz)}, &t, {{u0, 0}, {u1, 0}, {u1, th}, {u0, th}}, {}, index);
    botc.push_back(P(a0, -hz));
  }
  const cv::Scalar avg = cv::mean(o.top.empty() ? t : o.top);
  const cv::Vec3f cap{float(avg[0]), float(avg[1]), float(avg[2])};
  // Caps as flat polygons (the top is what a tilted camera sees).
  std::vector<Eigen::Vector3d> top_ring;
  for (int k = facets - 1; k >= 0; --k) top_ring.push_back(P(phi0 + 2 * M_PI * k / facets, hz));
  r.polygon(top_ring, nullptr, {}, cap, index);
  r.polygon(botc, nullptr, {}, cap, index);
}

void renderTable(const RenderScene& s, const PinholeCamera& cam, const Lighting& L, Canvas& c) {
  const Table& t = s.table;
  const Eigen::Matrix3d R = cam.world_from_camera.linear();
  const Eigen::Vector3d eye = cam.world_from_camera.translation();
  const Eigen::Vector3d n(0, 0, 1);
  cv::Mat mapx(cam.height, cam.width, CV_32F), mapy(cam.height, cam.width, CV_32F);
  cv::Mat on(cam.height, cam.width, CV_8U, cv::Scalar(0));
  cv::Mat gain(cam.height, cam.width, CV_32FC3);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      Eigen::Vector3d ray = R * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      mapx.at<float>(v, u) = mapy.at<float>(v, u) = 0;
      if (ray.z() >= -1e-9 || eye.z() <= t.z_m) continue;
      const double lambda = (t.z_m - eye.z()) / ray.z();
      const Eigen::Vector3d p = eye + lambda * ray;
      if (std::abs(p.x() - t.center_x_m) > t.half_x_m || std::abs(p.y() - t.center_y_m) > t.half_y_m) continue;
      on.at<uint8_t>(v, u) = 255;
      const double zc = (cam.world_from_camera.inverse() * p).z();
      c.depth.at<float>(v, u) = float(zc);
      mapx.at<float>(v, u) = float(p.x() / t.cloth_m_per_px);
      mapy.at<float>(v, u) = float(-p.y() / t.cloth_m_per_px);
      gain.at<cv::Vec3f>(v, u) = shade(L, p, n);
    }
  cv::Mat cloth;
  if (t.cloth.empty()) cloth = cv::Mat(8, 8, CV_8UC3, cv::Scalar(150, 150, 150));
  else cloth = t.cloth;
  // Wrap the coordinates into the tile (remap's BORDER_WRAP handles the rest).
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      float& x = mapx.at<float>(v, u);
      float& y = mapy.at<float>(v, u);
      x = float(std::fmod(std::fmod(double(x), cloth.cols) + cloth.cols, cloth.cols));
      y = float(std::fmod(std::fmod(double(y), cloth.rows) + cloth.rows, cloth.rows));
    }
  cv::Mat tex;
  cv::remap(cloth, tex, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_WRAP);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      if (on.at<uint8_t>(v, u)) {
        const cv::Vec3f g = gain.at<cv::Vec3f>(v, u);
        const cv::Vec3f b(tex.at<cv::Vec3b>(v, u));
        c.color.at<cv::Vec3f>(v, u) = cv::Vec3f(b[0] * g[0], b[1] * g[1], b[2] * g[2]);
      } else {
        // Backdrop: a wall, darker towards the top of the image.
        const float k = 0.6f + 0.4f * float(v) / cam.height;
        const cv::Vec3f bd(t.backdrop);
        const cv::Vec3f a = toBgr(L.ambient_rgb);
        c.color.at<cv::Vec3f>(v, u) = cv::Vec3f(bd[0] * k * (0.5f + a[0]), bd[1] * k * (0.5f + a[1]), bd[2] * k * (0.5f + a[2]));
      }
    }
}

// Warps the ideal image into the distorted one: each distorted pixel takes the ideal pixel of
// its undistorted normalized coordinate (OpenCV's undistortPoints, the iterative inverse).
// The maps depend only on the intrinsics and distortion: the last ones are kept per thread.
void distort(const PinholeCamera& cam, double k1, double k2, Canvas& c) {
  struct Maps {
    std::array<double, 8> key{};
    cv::Mat x, y;
  };
  thread_local Maps maps;
  const std::array<double, 8> key{cam.fx, cam.fy, cam.cx, cam.cy, double(cam.width), double(cam.height), k1, k2};
  cv::Mat& mapx = maps.x;
  cv::Mat& mapy = maps.y;
  if (maps.key != key || mapx.empty()) {
    const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    const cv::Vec<double, 5> D(k1, k2, 0, 0, 0);
    std::vector<cv::Point2f> px;
    px.reserve(size_t(cam.width) * cam.height);
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) px.emplace_back(float(u), float(v));
    std::vector<cv::Point2f> ideal;
    cv::undistortPoints(px, ideal, K, D, cv::noArray(), K,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-10));
    mapx.create(cam.height, cam.width, CV_32F);
    mapy.create(cam.height, cam.width, CV_32F);
    for (int v = 0, i = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u, ++i) {
        mapx.at<float>(v, u) = ideal[size_t(i)].x;
        mapy.at<float>(v, u) = ideal[size_t(i)].y;
      }
    maps.key = key;
  }
  cv::Mat color, depth, index;
  cv::remap(c.color, color, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::remap(c.depth, depth, mapx, mapy, cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  cv::remap(c.index, index, mapx, mapy, cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  c.color = color;
  c.depth = depth;
  c.index = index;
}

}  // namespace

PinholeCamera PinholeCamera::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double fx, double fy,
                                    int width, int height) {
  PinholeCamera c;
  c.fx = fx; c.fy = fy; c.width = width; c.height = height;
  c.cx = width / 2.0; c.cy = height / 2.0;
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x; R.col(1) = y; R.col(2) = z;
  c.world_from_camera = Eigen::Isometry3d::Identity();
  c.world_from_camera.linear() = R;
  c.world_from_camera.translation() = eye;
  return c;
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p_world, double* z_m) const {
  const Eigen::Vector3d p = world_from_camera.inverse() * p_world;
  if (z_m) *z_m = p.z();
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Lighting Lighting::ceilingFluorescent() {
  const Light top{Light::Type::kDirectional, {0.15, 0.35, -1.0}, {0.62, 0.64, 0.66}};
  return {"ceiling-fluorescent", {0.42, 0.42, 0.44}, {top}};
}

Lighting Lighting::sideBulb() {
  // Incandescent light is red-heavy and blue-poor; the camera's auto white balance takes out
  // part of it, leaving this warm cast.
  const Light bulb{Light::Type::kPoint, {0.45, -0.30, 0.30}, {1.30, 1.14, 0.92}, 0.55};
  return {"side-bulb", {0.17, 0.155, 0.135}, {bulb}};
}

RenderOutput render(const RenderScene& scene, const PinholeCamera& cam, const Lighting& lighting, const RenderOptions& opt) {
  if (cam.width < 1 || cam.height < 1 || cam.width > 8192 || cam.height > 8192)
    throw std::invalid_argument("render: image size out of range");
  Canvas c;
  c.color = cv::Mat(cam.height, cam.width, CV_32FC3, cv::Scalar(0, 0, 0));
  c.depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  c.index = cv::Mat(cam.height, cam.width, CV_16S, cv::Scalar(-1));
  if (scene.table.visible) renderTable(scene, cam, lighting, c);
  Rasterizer r(cam, lighting, c);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& o = scene.objects[i];
    if (o.front.empty() || o.front.type() != CV_8UC3)
      throw std::invalid_argument("render: object '" + o.name + "' needs an 8-bit BGR front texture");
    if (o.shape == Shape::kBox) renderBox(r, o, int(i));
    else renderCylinder(r, o, int(i), std::max(8, opt.cylinder_facets));
  }
  if (opt.k1 != 0.0 || opt.k2 != 0.0) distort(cam, opt.k1, opt.k2, c);
  if (opt.blur_sigma_px > 0) cv::GaussianBlur(c.color, c.color, cv::Size(0, 0), opt.blur_sigma_px);
  if (opt.exposure != 1.0) c.color *= opt.exposure;
  if (opt.noise_sigma > 0) {
    cv::Mat noise(c.color.size(), CV_32FC3);
    cv::RNG rng(opt.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, opt.noise_sigma);
    c.color += noise;
  }
  RenderOutput out;
  c.color.convertTo(out.bgr, CV_8UC3);  // saturates to [0, 255]
  out.object_index = c.index;
  out.depth_m = c.depth;
  return out;
}

}  // namespace apprentice::sim::camera
