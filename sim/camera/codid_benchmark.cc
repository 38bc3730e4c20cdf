#include "sim/camera/codid_benchmark.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace apprentice::sim::camera {
namespace {

cv::Mat load(const std::string& dir, const std::string& file) {
  cv::Mat m = cv::imread(dir + "/" + file, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error("CODID generator: texture " + dir + "/" + file + " missing or unreadable");
  return m;
}

// The largest region of the given aspect (w / h) centred near (cx, cy) (fractions of the
// image), scaled by `scale`.
cv::Mat cropAspect(const cv::Mat& img, double cx, double cy, double scale, double aspect) {
  double w = img.cols, h = img.cols / aspect;
  if (h > img.rows) { h = img.rows; w = h * aspect; }
  w *= scale; h *= scale;
  double x0 = std::clamp(cx * img.cols - w / 2, 0.0, img.cols - w), y0 = std::clamp(cy * img.rows - h / 2, 0.0, img.rows - h);
  cv::Rect r(int(x0), int(y0), std::max(2, int(w)), std::max(2, int(h)));
  return img(r & cv::Rect(0, 0, img.cols, img.rows)).clone();
}

// A mug's wrap-around texture: glazed white with the motif printed on the front and the back
// and a coloured rim band.
cv::Mat mugWrap(const cv::Mat& motif_src, double diameter_m, double height_m, cv::Scalar rim) {
  const int h = 120, w = int(std::lround(h * M_PI * diameter_m / height_m));
  cv::Mat t(h, w, CV_8UC3, cv::Scalar(228, 232, 235));
  const int mw = w * 30 / 100, mh = h * 62 / 100;
  cv::Mat motif;
  cv::resize(cropAspect(motif_src, 0.5, 0.5, 0.9, double(mw) / mh), motif, cv::Size(mw, mh), 0, 0, cv::INTER_AREA);
  motif.copyTo(t(cv::Rect(w / 2 - mw / 2, h * 22 / 100, mw, mh)));
  // The back copy straddles the wrap seam: its right half starts the texture, its left ends it.
  motif(cv::Rect(mw / 2, 0, mw - mw / 2, mh)).copyTo(t(cv::Rect(0, h * 22 / 100, mw - mw / 2, mh)));
  motif(cv::Rect(0, 0, mw / 2, mh)).copyTo(t(cv::Rect(w - mw / 2, h * 22 / 100, mw / 2, mh)));
  t(cv::Rect(0, 0, w, h * 12 / 100)).setTo(rim);
  return t;
}

TexturedObject box(const std::string& name, Eigen::Vector3d size, const cv::Mat& photo, double cx = 0.5, double cy = 0.5) {
  TexturedObject o;
  o.name = name;
  o.shape = Shape::kBox;
  o.size_m = size;
  o.front = cropAspect(photo, cx, cy, 0.95, size.x() / size.z());
  o.back = cropAspect(photo, 1 - cx, 1 - cy, 0.7, size.x() / size.z());
  o.side = cropAspect(photo, 0.15, 0.5, 0.5, size.y() / size.z());
  o.top = cropAspect(photo, 0.5, 0.15, 0.5, size.x() / size.y());
  return o;
}

TexturedObject flat(const std::string& name, Eigen::Vector3d size, const cv::Mat& photo) {
  TexturedObject o;
  o.name = name;
  o.shape = Shape::kBox;
  o.size_m = size;
  o.top = cropAspect(photo, 0.5, 0.5, 0.95, size.x() / size.y());
  cv::Mat pages(8, 64, CV_8UC3, cv::Scalar(215, 225, 230));
  o.front = o.back = o.side = pages;
  return o;
}

TexturedObject can(const std::string& name, double d, double h, const cv::Mat& wrap) {
  TexturedObject o;
  o.name = name;
  o.shape = Shape::kCylinder;
  o.size_m = {d, d, h};
  o.front = wrap;
  return o;
}

cv::Mat stripedCloth(std::mt19937_64& rng) {
  cv::Mat t(64, 64, CV_8UC3);
  std::normal_distribution<double> weave(0, 6);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool red = (x / 8) % 2 == 0;
      cv::Vec3d c = red ? cv::Vec3d(45, 40, 185) : cv::Vec3d(225, 230, 232);
      const double n = weave(rng);
      t.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(c[0] + n), cv::saturate_cast<uint8_t>(c[1] + n),
                                        cv::saturate_cast<uint8_t>(c[2] + n));
    }
  return t;
}

cv::Mat gingham(std::mt19937_64& rng) {
  cv::Mat t(48, 48, CV_8UC3);
  std::normal_distribution<double> weave(0, 5);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x) {
      const int k = ((x / 6) % 2) + ((y / 6) % 2);
      cv::Vec3d c = k == 0 ? cv::Vec3d(230, 228, 225) : k == 1 ? cv::Vec3d(190, 140, 110) : cv::Vec3d(150, 80, 40);
      const double n = weave(rng);
      t.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(c[0] + n), cv::saturate_cast<uint8_t>(c[1] + n),
                                        cv::saturate_cast<uint8_t>(c[2] + n));
    }
  return t;
}

bool isFlat(const TexturedObject& o) { return o.shape == Shape::kBox && o.size_m.z() < 0.04; }

struct Placed {
  Eigen::Vector2d xy;
  double radius;
  bool flat;
  double top_z;
};

cv::Rect boxOf(const cv::Mat& index, int i, int* count) {
  cv::Mat m = index == i;
  *count = cv::countNonZero(m);
  return *count ? cv::boundingRect(m) : cv::Rect();
}

}  // namespace

std::vector<TexturedObject> codidObjects(const std::string& dir) {
  std::vector<TexturedObject> v;
  v.push_back(box("rice-package", {0.075, 0.045, 0.13}, load(dir, "fruits.jpg"), 0.35, 0.5));
  v.push_back(box("raisin-box", {0.065, 0.03, 0.095}, load(dir, "butterfly.jpg")));
  v.push_back(can("soda-can", 0.066, 0.12, cropAspect(load(dir, "smarties.png"), 0.5, 0.5, 1.0, M_PI * 0.066 / 0.12)));
  v.push_back(can("mug-apple", 0.082, 0.095, mugWrap(load(dir, "apple.jpg"), 0.082, 0.095, cv::Scalar(40, 40, 170))));
  v.push_back(can("mug-orange", 0.082, 0.095, mugWrap(load(dir, "orange.jpg"), 0.082, 0.095, cv::Scalar(30, 110, 210))));
  v.push_back(can("mug-fish", 0.082, 0.095, mugWrap(load(dir, "HappyFish.jpg"), 0.082, 0.095, cv::Scalar(150, 90, 40))));
  v.push_back(box("cereal-box", {0.10, 0.045, 0.16}, load(dir, "baboon.jpg")));
  v.push_back(flat("book", {0.13, 0.18, 0.025}, load(dir, "starry_night.jpg")));
  v.push_back(box("tea-box", {0.07, 0.07, 0.10}, load(dir, "home.jpg"), 0.4, 0.5));
  v.push_back(box("juice", {0.06, 0.04, 0.13}, load(dir, "rubberwhale1.png")));
  // Distractors.
  v.push_back(flat("folder", {0.12, 0.16, 0.012}, load(dir, "squirrel_cls.jpg")));
  v.push_back(can("tin", 0.07, 0.11, cropAspect(load(dir, "graf1.png"), 0.5, 0.5, 1.0, M_PI * 0.07 / 0.11)));
  v.push_back(box("game-box", {0.09, 0.05, 0.12}, load(dir, "messi5.jpg")));
  v.push_back(box("toy-box", {0.08, 0.05, 0.10}, load(dir, "pic4.png")));
  return v;
}

CodidBenchmark generateCodid(const CodidOptions& opt) {
  if (opt.arrangements < 1 || opt.arrangements > 1000) throw std::runtime_error("CODID generator: arrangements must be in [1, 1000]");
  CodidBenchmark b;
  auto protos = codidObjects(opt.texture_dir);
  const double f = 330.0 * opt.width_px / 320.0;
  b.camera = PinholeCamera::lookAt({0, -0.60, 0.42}, {0, 0.06, 0.0}, f, f, opt.width_px, opt.height_px);
  std::mt19937_64 rng(opt.seed);
  const cv::Mat photo_cloth = cropAspect(load(opt.texture_dir, "aloeL.jpg"), 0.5, 0.6, 0.35, 1.0);
  cv::Mat photo_small;
  cv::resize(photo_cloth, photo_small, cv::Size(160, 160), 0, 0, cv::INTER_AREA);
  const Lighting lights[2] = {Lighting::ceilingFluorescent(), Lighting::sideBulb()};

  // Training: each target alone, front to the camera, training lighting, on black.
  for (int i = 0; i < 10; ++i) {
    RenderScene s;
    s.table.visible = false;
    TexturedObject o = protos[i];
    o.world_from_object = Eigen::Isometry3d::Identity();
    o.world_from_object.translation() = Eigen::Vector3d(0, 0.02, o.size_m.z() / 2);
    s.objects.push_back(o);
    RenderOptions ro;
    ro.seed = opt.seed * 1000 + i;
    auto out = render(s, b.camera, lights[0], ro);
    int n = 0;
    cv::Rect bb = boxOf(out.object_index, 0, &n);
    if (n < 50) throw std::runtime_error("CODID generator: training view of " + o.name + " is empty");
    bb = cv::Rect(bb.x - 3, bb.y - 3, bb.width + 6, bb.height + 6) & cv::Rect(0, 0, opt.width_px, opt.height_px);
    TrainingImage t;
    t.name = o.name;
    cv::Mat mask = out.object_index(bb) == 0;
    t.bgr = cv::Mat(bb.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    out.bgr(bb).copyTo(t.bgr, mask);
    t.mask = mask;
    b.training.push_back(t);
  }
  for (int i = 10; i < 14; ++i) b.distractors.push_back(protos[i].name);

  std::uniform_real_distribution<double> ux(-0.26, 0.26), uy(-0.16, 0.22), u01(0, 1);
  for (int a = 0; a < opt.arrangements; ++a) {
    RenderScene s;
    s.table.half_x_m = 0.9;
    s.table.half_y_m = 0.6;
    s.table.cloth = a % 3 == 0 ? stripedCloth(rng) : a % 3 == 1 ? gingham(rng) : photo_small;
    s.table.cloth_m_per_px = a % 3 == 2 ? 0.0012 : 0.0015;
    std::vector<int> unoccluded;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 60) throw std::runtime_error("CODID generator: no arrangement with all targets visible");
      s.objects.clear();
      std::vector<Placed> placed;
      // Flat objects first so others can stand on them.
      std::vector<int> order(14);
      for (int i = 0; i < 14; ++i) order[i] = i;
      std::stable_partition(order.begin(), order.end(), [&](int i) { return isFlat(protos[i]); });
      std::vector<TexturedObject> objs(14);
      for (int i : order) {
        TexturedObject o = protos[i];
        const bool fl = isFlat(o);
        const bool lying = !fl && o.shape == Shape::kBox && u01(rng) < 0.25;
        double yaw;
        if (fl || o.shape == Shape::kCylinder) yaw = (u01(rng) * 2 - 1) * M_PI;
        else yaw = (u01(rng) * 2 - 1) * 70.0 * M_PI / 180.0;
        const Eigen::Vector2d foot = lying ? Eigen::Vector2d(o.size_m.x(), o.size_m.z()) : Eigen::Vector2d(o.size_m.x(), o.size_m.y());
        const double radius = 0.42 * foot.norm();
        Eigen::Vector2d xy;
        double base_z = 0;
        double need = 1.0;
        for (int tries = 0;; ++tries) {
          if (tries % 200 == 199) need *= 0.85;
          xy = {ux(rng), uy(rng)};
          bool ok = true;
          base_z = 0;
          for (const auto& p : placed) {
            const double dist = (p.xy - xy).norm();
            if (p.flat && !fl) {
              if (dist < p.radius) base_z = std::max(base_z, p.top_z);  // standing on a book
              continue;
            }
            if (dist < need * (p.radius + radius)) { ok = false; break; }
          }
          if (ok) break;
        }
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        double half_h = o.size_m.z() / 2;
        if (lying) {
          R = R * Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
          half_h = o.size_m.y() / 2;
        }
        T.linear() = R;
        T.translation() = Eigen::Vector3d(xy.x(), xy.y(), base_z + half_h);
        o.world_from_object = T;
        placed.push_back({xy, radius, fl, base_z + 2 * half_h});
        objs[i] = o;
      }
      s.objects = objs;
      // Every target must keep at least 35 % of its unoccluded pixels (and 80 px).
      RenderOptions quick;
      quick.noise_sigma = 0;
      quick.blur_sigma_px = 0;
      auto full = render(s, b.camera, lights[0], quick);
      bool ok = true;
      unoccluded.assign(10, 0);
      for (int i = 0; i < 10 && ok; ++i) {
        RenderScene alone;
        alone.table.visible = false;
        alone.objects = {s.objects[i]};
        auto one = render(alone, b.camera, lights[0], quick);
        const int all = cv::countNonZero(one.object_index == 0);
        const int vis = cv::countNonZero(full.object_index == i);
        unoccluded[i] = all;
        if (vis < 80 || vis < 0.35 * all) ok = false;
      }
      if (ok) break;
    }
    for (int l = 0; l < 2; ++l) {
      RenderOptions ro;
      ro.seed = opt.seed * 100000 + a * 2 + l;
      auto out = render(s, b.camera, lights[l], ro);
      TestImage t;
      t.arrangement = a;
      t.lighting = l;
      t.bgr = out.bgr;
      for (int i = 0; i < 10; ++i) {
        LabelledBox lb;
        lb.name = protos[i].name;
        lb.box = boxOf(out.object_index, i, &lb.visible_px);
        t.targets.push_back(lb);
      }
      b.tests.push_back(t);
    }
  }
  return b;
}

}  // namespace apprentice::sim::camera
