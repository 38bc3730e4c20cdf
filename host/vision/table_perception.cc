#include "host/vision/table_perception.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <opencv2/features2d.hpp>

#include "common/error.h"
#include "host/vision/sift_verifier.h"

namespace apprentice::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A pair of the fit: a stored object-frame point (x, y) and the table point its matched
// scene feature back-projects to.
struct Correspondence {
  cv::Point2d object_m, table_m;
};

struct RigidFit {
  cv::Vec3d motion{0, 0, 0};  // t_x, t_y, theta_rad
  std::vector<int> inliers;
};

cv::Point2d apply(const cv::Vec3d& m, cv::Point2d p) {
  const double c = std::cos(m[2]), s = std::sin(m[2]);
  return {c * p.x - s * p.y + m[0], s * p.x + c * p.y + m[1]};
}

std::vector<int> inliersOf(const std::vector<Correspondence>& pairs, const cv::Vec3d& m, double tol) {
  std::vector<int> in;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const cv::Point2d d = apply(m, pairs[i].object_m) - pairs[i].table_m;
    if (d.dot(d) <= tol * tol) in.push_back(static_cast<int>(i));
  }
  return in;
}

cv::Vec3d fitSubset(const std::vector<Correspondence>& pairs, const std::vector<int>& idx) {
  std::vector<cv::Point2d> p, q;
  for (int i : idx) {
    p.push_back(pairs[i].object_m);
    q.push_back(pairs[i].table_m);
  }
  return fitRigid2d(p, q);
}

// RANSAC over two-pair samples (two points fix a rigid motion of the plane), then least
// squares on the inliers, twice, so the final inlier set is that of the refined motion.
RigidFit ransacRigid(const std::vector<Correspondence>& pairs, const TablePerceptionOptions& opt, std::mt19937_64& rng) {
  RigidFit best;
  const int n = static_cast<int>(pairs.size());
  if (n < 2) return best;
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int it = 0; it < opt.ransac_iterations; ++it) {
    const int a = pick(rng), b = pick(rng);
    if (a == b) continue;
    const cv::Point2d dp = pairs[a].object_m - pairs[b].object_m, dq = pairs[a].table_m - pairs[b].table_m;
    const double lp = std::hypot(dp.x, dp.y), lq = std::hypot(dq.x, dq.y);
    // A rigid motion keeps distances: a sample that does not cannot hold two inliers.
    if (lp < 0.005 || std::abs(lp - lq) > 2 * opt.ransac_m) continue;
    const cv::Vec3d m = fitSubset(pairs, {a, b});
    std::vector<int> in = inliersOf(pairs, m, opt.ransac_m);
    if (in.size() > best.inliers.size()) {
      best.motion = m;
      best.inliers = std::move(in);
    }
  }
  for (int refine = 0; refine < 2 && best.inliers.size() >= 2; ++refine) {
    const cv::Vec3d m = fitSubset(pairs, best.inliers);
    std::vector<int> in = inliersOf(pairs, m, opt.ransac_m);
    if (in.size() < 2) break;
    best.motion = m;
    best.inliers = std::move(in);
  }
  if (best.inliers.size() >= 2) best.motion = fitSubset(pairs, best.inliers);
  return best;
}

// The stored features of one object, flattened over its views.
struct ObjectFeatures {
  cv::Mat descriptors;
  std::vector<cv::Point3f> points;
};

// The scene's SIFT features, extracted once for all objects.
struct SceneFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

// Matches the object's stored features with the scene's inside `region` and fits the pose.
PerceivedObject poseInRegion(const CalibratedCamera& cal, const TableObject& object, const ObjectFeatures& stored,
                             const SceneFeatures& scene, cv::Rect region, const TablePerceptionOptions& opt,
                             std::mt19937_64& rng) {
  PerceivedObject r;
  r.name = object.name;
  r.region = region;
  std::vector<int> in_region;
  for (size_t i = 0; i < scene.keypoints.size(); ++i)
    if (region.contains(cv::Point(cvRound(scene.keypoints[i].pt.x), cvRound(scene.keypoints[i].pt.y))))
      in_region.push_back(static_cast<int>(i));
  if (in_region.size() < 2 || stored.descriptors.rows == 0) return r;
  cv::Mat region_descriptors(static_cast<int>(in_region.size()), scene.descriptors.cols, CV_32F);
  for (size_t k = 0; k < in_region.size(); ++k)
    scene.descriptors.row(in_region[k]).copyTo(region_descriptors.row(static_cast<int>(k)));
  // Object features query the region's: a feature stored in two overlapping views then
  // matches the same scene feature twice, which the fit tolerates, instead of failing the
  // ratio test against its own copy.
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(stored.descriptors, region_descriptors, knn, 2);
  std::vector<Correspondence> pairs;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= opt.ratio * m[1].distance) continue;
    const cv::Point3f& p = stored.points[m[0].queryIdx];
    const cv::Point2f px = scene.keypoints[in_region[m[0].trainIdx]].pt;
    // The scene feature shows the stored surface point, whose height above the table does
    // not change when the object slides or turns on it: its ray meets that height's plane
    // at the point's table position.
    const auto on_plane = pixelToPlane(cal, px, opt.support_z_m + p.z);
    if (!on_plane) continue;
    pairs.push_back({{p.x, p.y}, {on_plane->x(), on_plane->y()}});
  }
  r.matches = static_cast<int>(pairs.size());
  const RigidFit fit = ransacRigid(pairs, opt, rng);
  r.inliers = static_cast<int>(fit.inliers.size());
  if (r.inliers < 2) return r;
  r.x_m = fit.motion[0];
  r.y_m = fit.motion[1];
  r.theta_deg = std::remainder(fit.motion[2] * 180 / kPi, 360.0);
  double sq = 0, spread = 0;
  for (int i : fit.inliers) {
    const cv::Point2d d = apply(fit.motion, pairs[i].object_m) - pairs[i].table_m;
    sq += d.dot(d);
    for (int j : fit.inliers) {
      const cv::Point2d e = pairs[i].object_m - pairs[j].object_m;
      spread = std::max(spread, std::hypot(e.x, e.y));
    }
  }
  r.rms_m = std::sqrt(sq / fit.inliers.size());
  r.theta_defined = spread >= 0.005;
  return r;
}

}  // namespace

cv::Vec3d fitRigid2d(const std::vector<cv::Point2d>& p, const std::vector<cv::Point2d>& q) {
  if (p.size() != q.size() || p.size() < 2) throw Error("fitRigid2d: needs at least 2 pairs of points");
  cv::Point2d pm(0, 0), qm(0, 0);
  for (size_t i = 0; i < p.size(); ++i) {
    pm += p[i];
    qm += q[i];
  }
  pm *= 1.0 / p.size();
  qm *= 1.0 / q.size();
  // The rotation maximizing sum q'.R p' (centred): theta = atan2(sum p' x q', sum p' . q').
  double s = 0, c = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d a = p[i] - pm, b = q[i] - qm;
    c += a.x * b.x + a.y * b.y;
    s += a.x * b.y - a.y * b.x;
  }
  const double theta = std::atan2(s, c);
  const cv::Point2d t = qm - apply(cv::Vec3d(0, 0, theta), pm);
  return {t.x, t.y, theta};
}

std::vector<PerceivedObject> perceiveTableObjects(const CalibratedCamera& cal, const cv::Mat& image,
                                                  const std::vector<TableObject>& objects,
                                                  const TablePerceptionOptions& opt) {
  if (!cal.base_from_camera)
    throw Error("calibration '" + cal.name + "' has no base_from_camera: locate the camera first");
  if (image.empty()) throw Error("perception: the image is empty");
  if (image.type() != CV_8UC3) throw Error("perception: the image must be 8-bit colour (BGR)");
  if (image.cols != cal.width_px || image.rows != cal.height_px)
    throw Error("perception: the image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " pixels, the calibration '" + cal.name + "' is for " + std::to_string(cal.width_px) + "x" +
                std::to_string(cal.height_px));
  if (!(opt.ransac_m > 0 && opt.ratio > 0 && opt.ratio <= 1 && opt.min_inliers >= 2 && opt.hypotheses >= 0))
    throw Error("perception: options need ransac_m > 0, ratio in (0, 1], min_inliers >= 2, hypotheses >= 0");
  std::set<std::string> names;
  for (const auto& o : objects)
    if (!names.insert(o.name).second) throw Error("perception: two objects are named '" + o.name + "'");

  SceneFeatures scene;
  extractSift(image, cv::Mat(), scene.keypoints, scene.descriptors);
  std::mt19937_64 rng(opt.seed);
  const cv::Rect whole(0, 0, image.cols, image.rows);
  std::vector<PerceivedObject> out;
  for (const auto& object : objects) {
    const ObjectFeatures stored{object.allDescriptors(), object.allObjectPoints()};
    PerceivedObject best;
    if (opt.hypotheses > 0) {
      const Detection det = detectObject(image, object.appearance, opt.detection);
      const cv::Size train = object.appearance.box.size();
      const int gx = static_cast<int>(std::ceil(opt.roi_grow * train.width));
      const int gy = static_cast<int>(std::ceil(opt.roi_grow * train.height));
      for (size_t h = 0; h < det.hypotheses.size() && static_cast<int>(h) < opt.hypotheses; ++h) {
        const cv::Rect s = det.hypotheses[h].segment;
        const cv::Rect region = cv::Rect(s.x - gx, s.y - gy, s.width + 2 * gx, s.height + 2 * gy) & whole;
        PerceivedObject r = poseInRegion(cal, object, stored, scene, region, opt, rng);
        r.score = det.hypotheses[h].score;
        if (r.inliers > best.inliers) best = r;
      }
    }
    if (best.inliers < opt.min_inliers && opt.whole_image_fallback) {
      PerceivedObject r = poseInRegion(cal, object, stored, scene, whole, opt, rng);
      r.score = 0;
      if (r.inliers > best.inliers) best = r;
    }
    if (best.inliers >= opt.min_inliers) out.push_back(best);
  }
  return out;
}

}  // namespace apprentice::vision
