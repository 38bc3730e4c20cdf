#include "host/vision/object_learning.h"

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::vision {

double differencingScore(const cv::Mat& mask, const ObjectLearningParams& p) {
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 < 1) return std::numeric_limits<double>::infinity();
  const double vx = m.mu20 / m.m00, vy = m.mu02 / m.m00;  // spatial variance of the pixels
  const double W = mask.cols, H = mask.rows;
  const double kept = m.m00 / (W * H);
  return (vx + vy) / (W * W + H * H) + p.lambda * p.min_fraction / kept;
}

LearnedObjectImage learnObjectFromDifference(const cv::Mat& bg, const cv::Mat& scene, const ObjectLearningParams& p) {
  if (bg.empty() || scene.empty()) throw Error("learn-object: empty background or scene image");
  if (bg.size() != scene.size()) throw Error("learn-object: background and scene differ in size");
  if (bg.type() != scene.type()) throw Error("learn-object: background and scene differ in pixel type");
  if (bg.depth() != CV_8U) throw Error("learn-object: images must be 8-bit");
  if (p.theta_min < 0 || p.theta_max > 255 || p.theta_min > p.theta_max) throw Error("learn-object: bad threshold range");
  cv::Mat diff;
  cv::absdiff(bg, scene, diff);
  if (diff.channels() > 1) {
    std::vector<cv::Mat> ch;
    cv::split(diff, ch);
    cv::Mat mx = ch[0];
    for (size_t i = 1; i < ch.size(); ++i) cv::max(mx, ch[i], mx);
    diff = mx;
  }
  // Histogram of differences: the kept set for theta is diff > theta; test every theta.
  LearnedObjectImage best;
  best.score = std::numeric_limits<double>::infinity();
  for (int t = p.theta_min; t <= p.theta_max; ++t) {
    cv::Mat m = diff > t;
    const double s = differencingScore(m, p);
    if (s < best.score) { best.score = s; best.theta = t; }
  }
  if (!std::isfinite(best.score)) throw Error("learn-object: the scene does not differ from the background");
  cv::Mat mask = diff > best.theta;
  // Erode (drop noise), dilate (close holes, grow back), erode (restore the outline); the
  // result is filled from the original scene, so grown pixels are real pixels, not black.
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * p.morph_px + 1, 2 * p.morph_px + 1));
  cv::erode(mask, mask, k);
  cv::dilate(mask, mask, k, cv::Point(-1, -1), 3);
  cv::erode(mask, mask, k, cv::Point(-1, -1), 2);
  // Keep the largest connected region: the object is one blob where it was placed.
  cv::Mat lab, stats, cent;
  const int n = cv::connectedComponentsWithStats(mask, lab, stats, cent, 8);
  int bi = -1, ba = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > ba) { ba = stats.at<int>(i, cv::CC_STAT_AREA); bi = i; }
  if (bi < 0) throw Error("learn-object: nothing left after the morphological clean-up");
  best.mask = lab == bi;
  best.object = cv::Mat::zeros(scene.size(), scene.type());
  scene.copyTo(best.object, best.mask);
  best.box = cv::boundingRect(best.mask);
  return best;
}

}  // namespace apprentice::vision
