#include "host/vision/rotation_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "host/vision/cooccurrence_histogram.h"

namespace apprentice::vision {
namespace {

double wrapDeg(double a) {
  a = std::fmod(a + 180.0, 360.0);
  if (a < 0) a += 360.0;
  return a - 180.0;
}

}  // namespace

std::vector<float> orientedCooccurrenceHistogram(const cv::Mat& labels, int n, int d_max) {
  if (labels.type() != CV_16S) throw Error("oriented histogram: labels must be CV_16S");
  if (n < 1 || n > 400) throw Error("oriented histogram: N must be in [1, 400]");
  if (d_max < 1 || d_max > 64) throw Error("oriented histogram: d_max must be in [1, 64]");
  const size_t nn = static_cast<size_t>(n) * n;
  std::vector<double> h(2 * nn, 0.0);
  struct Off { int dx, dy; size_t cls; };
  std::vector<Off> offs;
  for (int dy = 0; dy <= d_max; ++dy)
    for (int dx = -d_max; dx <= d_max; ++dx) {
      if (dx * dx + dy * dy > d_max * d_max || (dx == 0 && dy == 0)) continue;  // no distance-0 pairs
      if (dy == 0 && dx < 0) continue;
      offs.push_back({dx, dy, dx >= 0 ? 0u : 1u});
    }
  for (int y = 0; y < labels.rows; ++y) {
    const int16_t* row = labels.ptr<int16_t>(y);
    for (int x = 0; x < labels.cols; ++x) {
      const int a = row[x];
      if (a < 0) continue;
      for (const auto& o : offs) {
        const int xx = x + o.dx, yy = y + o.dy;
        if (xx < 0 || xx >= labels.cols || yy >= labels.rows) continue;
        const int b = labels.at<int16_t>(yy, xx);
        if (b < 0) continue;
        h[o.cls * nn + static_cast<size_t>(a) * n + b] += 1.0;
      }
    }
  }
  double s = 0;
  for (double v : h) s += v;
  std::vector<float> out(h.size(), 0.0f);
  if (s > 0)
    for (size_t i = 0; i < h.size(); ++i) out[i] = static_cast<float>(h[i] / s);
  return out;
}

RotationEstimator RotationEstimator::train(const std::vector<LabelledView>& views, const DescriptorSpec& spec,
                                           const RotationParams& p) {
  if (views.empty()) throw Error("rotation estimation: no training views");
  if (!(p.sigma_deg >= 0) || !(p.step_deg > 0) || p.step_deg > 90) throw Error("rotation estimation: bad sigma or step");
  RotationEstimator r;
  r.spec_ = spec;
  r.params_ = p;
  std::vector<cv::Mat> descs, masks;
  for (size_t i = 0; i < views.size(); ++i) {
    descs.push_back(computeDescriptors(views[i].image, spec, "training view " + std::to_string(i)));
    masks.push_back(views[i].mask);
  }
  r.scheme_ = ClusterScheme::train(descs, masks, p.clusters, p.alpha, p.seed);
  for (size_t i = 0; i < views.size(); ++i) {
    cv::Mat l = r.scheme_.quantize(descs[i], views[i].mask);
    r.hists_.push_back(orientedCooccurrenceHistogram(l, p.clusters, p.d_max_px));
    r.angles_.push_back(wrapDeg(views[i].angle_deg));
  }
  return r;
}

RotationEstimate RotationEstimator::estimate(const cv::Mat& image, const cv::Mat& mask) const {
  cv::Mat l = scheme_.quantize(computeDescriptors(image, spec_, "image"), mask);
  const auto h = orientedCooccurrenceHistogram(l, params_.clusters, params_.d_max_px);
  RotationEstimate e;
  for (const auto& t : hists_) e.match.push_back(histogramIntersection(h, t));  // eq. 3.1
  const int steps = static_cast<int>(std::round(360.0 / params_.step_deg));
  e.likelihood.assign(steps, 0.0);
  const double s = params_.sigma_deg;
  int best = 0;
  for (int k = 0; k < steps; ++k) {
    const double beta = -180.0 + k * params_.step_deg;
    if (s > 0) {
      double num = 0, den = 0;
      for (size_t i = 0; i < hists_.size(); ++i) {
        const double d = wrapDeg(beta - angles_[i]);
        const double g = std::exp(-d * d / (2 * s * s)) / (s * std::sqrt(2 * M_PI));  // eq. 3.5
        num += e.match[i] * g;
        den += g;
      }
      e.likelihood[k] = den > 1e-300 ? num / den : 0.0;  // eq. 3.4
    } else {
      // Winner takes all: P(beta) is the match of the nearest view.
      double nd = 1e9;
      for (size_t i = 0; i < hists_.size(); ++i) {
        const double d = std::abs(wrapDeg(beta - angles_[i]));
        if (d < nd) { nd = d; e.likelihood[k] = e.match[i]; }
      }
    }
    if (e.likelihood[k] > e.likelihood[best]) best = k;
  }
  e.angle_deg = -180.0 + best * params_.step_deg;
  // Eq. 3.10 over the training match values.
  std::vector<double> m = e.match;
  std::sort(m.begin(), m.end(), std::greater<double>());
  double avg = 0;
  for (double v : m) avg += v;
  avg /= m.size();
  if (m.size() < 2) e.confidence = std::numeric_limits<double>::infinity();
  else e.confidence = (m[1] - avg) > 1e-12 ? (m[0] - avg) / (m[1] - avg) : std::numeric_limits<double>::infinity();
  return e;
}

}  // namespace apprentice::vision
