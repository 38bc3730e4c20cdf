#include "host/vision/detection_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::vision {
namespace {

// Thread CPU time: on a shared, busy machine it counts our work, not our waiting.
struct Clock {
  using time_point = double;
  static double now() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
  }
};
double msSince(double t0) { return Clock::now() - t0; }

struct Tally {
  int hit[2] = {0, 0}, total[2] = {0, 0};
  void add(int lighting, const cv::Rect& box, cv::Point2d p, bool found) {
    if (box.area() == 0) return;
    const int l = lighting == 0 ? 0 : 1;
    ++total[l];
    if (found && box.contains(cv::Point(int(std::floor(p.x)), int(std::floor(p.y))))) ++hit[l];
  }
};

DetectionRateReport finish(const std::string& method, const Tally& t, double total_ms, int images, int searches) {
  DetectionRateReport r;
  r.set_method(method);
  r.set_same_lighting(t.total[0] ? double(t.hit[0]) / t.total[0] : 0);
  r.set_changed_lighting(t.total[1] ? double(t.hit[1]) / t.total[1] : 0);
  r.set_ms_per_image(images ? total_ms / images : 0);
  r.set_ms_per_search(searches ? total_ms / searches : 0);
  return r;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// The objects learned over one 6d scheme (trainObjectsShared) with `seed`; clusters 0 is the
/// spec's default N.
std::vector<LearnedObject> learnShared6d(const std::vector<BenchObject>& objects, uint64_t seed, int clusters = 0) {
  std::vector<cv::Mat> imgs, masks;
  std::vector<std::string> names;
  for (const auto& o : objects) { imgs.push_back(o.bgr); masks.push_back(o.mask); names.push_back(o.name); }
  TrainOptions opt;
  opt.seed = seed;
  opt.with_sift = false;
  opt.clusters = clusters;
  return trainObjectsShared(imgs, masks, names, parseDescriptorSpec("6d"), opt);
}

// One cluster scheme shared by all objects (3.3.2): the image is quantized once per image.
DetectionRateReport runShared(const std::string& method, const std::vector<BenchObject>& objects,
                   const std::vector<BenchScene>& scenes, uint64_t seed, int window) {
  auto learned = learnShared6d(objects, seed);
  DetectionParams p;
  p.window_px = window;
  p.stride_px = window / 2;
  p.max_hypotheses = 1;
  Tally t;
  double ms = 0;
  for (const auto& s : scenes) {
    auto t0 = Clock::now();
    auto ds = detectObjectsShared(s.bgr, learned, p);
    ms += msSince(t0);
    for (size_t i = 0; i < ds.size(); ++i) {
      const auto& h = ds[i].hypotheses.front();
      t.add(s.lighting, i < s.boxes.size() ? s.boxes[i] : cv::Rect(), {h.window.x + h.window.width / 2.0, h.window.y + h.window.height / 2.0}, true);
    }
  }
  return finish(method, t, ms, int(scenes.size()), int(scenes.size() * learned.size()));
}

DetectionRateReport runHistogram(const std::string& method, const std::vector<BenchObject>& objects,
                      const std::vector<BenchScene>& scenes, uint64_t seed, int window) {
  const bool chi = method == "6d-chi-square";
  const DescriptorSpec spec = parseDescriptorSpec(chi ? "6d" : method);
  std::vector<LearnedObject> learned;
  TrainOptions opt;
  opt.seed = seed;
  opt.with_sift = false;
  for (const auto& o : objects) learned.push_back(trainObject(o.bgr, o.mask, o.name, spec, opt));
  DetectionParams p;
  p.window_px = window;
  p.stride_px = window / 2;
  if (chi) p.similarity = Similarity::kChiSquare;
  p.max_hypotheses = 1;
  Tally t;
  double ms = 0;
  int searches = 0;
  for (const auto& s : scenes) {
    for (size_t i = 0; i < learned.size(); ++i) {
      auto t0 = Clock::now();
      Detection d = detectObject(s.bgr, learned[i], p);
      ms += msSince(t0);
      ++searches;
      const auto& h = d.hypotheses.front();
      const cv::Point2d c(h.window.x + h.window.width / 2.0, h.window.y + h.window.height / 2.0);
      t.add(s.lighting, i < s.boxes.size() ? s.boxes[i] : cv::Rect(), c, true);
    }
  }
  return finish(method, t, ms, int(scenes.size()), searches);
}

// Feature matching peer: ratio-test matches, then the training box centre through a RANSAC
// homography when one fits with >= 4 inliers, else the median of the matched scene points.
DetectionRateReport runFeatures(const std::string& method, const std::vector<BenchObject>& objects,
                     const std::vector<BenchScene>& scenes) {
  const bool sift = method == "sift";
  cv::Ptr<cv::Feature2D> f = sift ? cv::Ptr<cv::Feature2D>(cv::SIFT::create())
                                  : cv::Ptr<cv::Feature2D>(cv::ORB::create(1000, 1.2f, 8, 15, 0, 2, cv::ORB::HARRIS_SCORE, 15));
  cv::BFMatcher matcher(sift ? cv::NORM_L2 : cv::NORM_HAMMING);
  struct Train { std::vector<cv::KeyPoint> k; cv::Mat d; cv::Point2d centre; };
  std::vector<Train> train;
  for (const auto& o : objects) {
    Train t;
    cv::Mat g;
    cv::cvtColor(o.bgr, g, cv::COLOR_BGR2GRAY);
    f->detectAndCompute(g, o.mask, t.k, t.d);
    cv::Rect bb = cv::boundingRect(o.mask);
    t.centre = {bb.x + bb.width / 2.0, bb.y + bb.height / 2.0};
    train.push_back(t);
  }
  Tally tally;
  double ms = 0;
  int searches = 0;
  for (const auto& s : scenes) {
    auto t0 = Clock::now();
    cv::Mat g;
    cv::cvtColor(s.bgr, g, cv::COLOR_BGR2GRAY);
    std::vector<cv::KeyPoint> k;
    cv::Mat d;
    f->detectAndCompute(g, cv::noArray(), k, d);
    std::vector<std::pair<bool, cv::Point2d>> result(train.size(), {false, {}});
    for (size_t i = 0; i < train.size(); ++i) {
      ++searches;
      if (train[i].d.empty() || d.rows < 2) continue;
      std::vector<std::vector<cv::DMatch>> knn;
      matcher.knnMatch(train[i].d, d, knn, 2);
      std::vector<cv::Point2f> src, dst;
      for (const auto& m : knn)
        if (m.size() == 2 && m[0].distance < 0.8f * m[1].distance) {
          src.push_back(train[i].k[m[0].queryIdx].pt);
          dst.push_back(k[m[0].trainIdx].pt);
        }
      if (dst.empty()) continue;
      cv::Point2d loc;
      bool located = false;
      if (src.size() >= 4) {
        std::vector<uint8_t> inl;
        cv::Mat H = cv::findHomography(src, dst, cv::RANSAC, 4.0, inl);
        if (!H.empty() && cv::countNonZero(inl) >= 4) {
          std::vector<cv::Point2d> c = {train[i].centre}, out;
          cv::perspectiveTransform(c, out, H);
          loc = out[0];
          located = std::isfinite(loc.x) && std::isfinite(loc.y);
        }
      }
      if (!located) {
        std::vector<float> xs, ys;
        for (auto& p : dst) { xs.push_back(p.x); ys.push_back(p.y); }
        std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
        std::nth_element(ys.begin(), ys.begin() + ys.size() / 2, ys.end());
        loc = {xs[xs.size() / 2], ys[ys.size() / 2]};
      }
      result[i] = {true, loc};
    }
    ms += msSince(t0);
    for (size_t i = 0; i < train.size(); ++i)
      tally.add(s.lighting, i < s.boxes.size() ? s.boxes[i] : cv::Rect(), result[i].second, result[i].first);
  }
  return finish(method, tally, ms, int(scenes.size()), searches);
}

}  // namespace

const std::vector<std::string>& benchMethodNames() {
  static const std::vector<std::string> n = {"color-histogram", "cch", "4d", "5d-gradient", "5d-laplacian",
                                             "6d", "10d", "6d-chi-square", "6d-shared", "sift", "orb"};
  return n;
}

DetectionRateReport runDetectionBenchmark(const std::string& method, const std::vector<BenchObject>& objects,
                               const std::vector<BenchScene>& scenes, uint64_t seed, int window) {
  const auto& names = benchMethodNames();
  if (window < 2 || window % 2) throw Error("benchmark: window must be an even number of pixels");
  if (std::find(names.begin(), names.end(), method) == names.end()) throw Error("unknown benchmark method '" + method + "'");
  if (objects.empty() || scenes.empty()) throw Error("benchmark: no objects or no scenes");
  if (method == "sift" || method == "orb") return runFeatures(method, objects, scenes);
  if (method == "6d-shared") return runShared(method, objects, scenes, seed, window);
  return runHistogram(method, objects, scenes, seed, window);
}

SearchSpeedReport measureSearchSpeed(const BenchObject& object, const cv::Mat& scene, int reps, const std::string& method,
                                int window, int clusters) {
  if (reps < 1) throw Error("speed: repetitions must be >= 1");
  TrainOptions opt;
  opt.with_sift = false;
  opt.clusters = clusters;
  LearnedObject o = trainObject(object.bgr, object.mask, object.name, parseDescriptorSpec(method), opt);
  std::vector<double> full, quant, base, desc, votes;
  DetectionParams p;
  p.window_px = window;
  p.stride_px = window / 2;
  cv::Mat tmpl = object.bgr, out;
  for (int i = 0; i < reps; ++i) {
    auto t0 = Clock::now();
    cv::Mat labels = o.quantize(scene);
    quant.push_back(msSince(t0));
    t0 = Clock::now();
    computeDescriptors(scene, o.spec);
    desc.push_back(msSince(t0));
    t0 = Clock::now();
    rankedHypotheses(computeObjectVoteMatrix(labels, o.layout(), o.histogram, p), p, scene.size());
    votes.push_back(msSince(t0));
    t0 = Clock::now();
    detectObject(scene, o, p);
    full.push_back(msSince(t0));
    t0 = Clock::now();
    cv::matchTemplate(scene, tmpl, out, cv::TM_CCOEFF_NORMED);
    double mx;
    cv::Point loc;
    cv::minMaxLoc(out, nullptr, &mx, nullptr, &loc);
    base.push_back(msSince(t0));
  }
  SearchSpeedReport s;
  s.set_rfch_ms(median(full));
  s.set_quantize_ms(median(quant));
  s.set_descriptors_ms(median(desc));
  s.set_votes_ms(median(votes));
  s.set_simd(detail::simdLevelName(detail::searchSimdLevel()));
  s.set_baseline_match_template_ms(median(base));
  s.set_ratio_to_baseline(s.baseline_match_template_ms() > 0 ? s.rfch_ms() / s.baseline_match_template_ms() : 0);
  s.set_repetitions(static_cast<uint32_t>(reps));
  return s;
}

FrameSpeedReport measureFrameSpeed(const std::vector<BenchObject>& objects, const cv::Mat& frame, int reps,
                                   int window, uint64_t seed) {
  if (reps < 1) throw Error("frame speed: repetitions must be >= 1");
  if (objects.empty()) throw Error("frame speed: no objects");
  for (const auto& o : objects)
    if (o.bgr.cols > frame.cols || o.bgr.rows > frame.rows)
      throw Error("frame speed: object '" + o.name + "' is larger than the frame");
  const std::vector<LearnedObject> learned = learnShared6d(objects, seed, 80);
  DetectionParams p;
  p.window_px = window;
  p.stride_px = window / 2;
  p.max_hypotheses = 1;
  using Wall = std::chrono::steady_clock;
  auto msSinceWall = [](Wall::time_point t0) { return std::chrono::duration<double, std::milli>(Wall::now() - t0).count(); };
  std::vector<double> search, base;
  cv::Mat out;
  for (int i = 0; i <= reps; ++i) {
    auto t0 = Wall::now();
    detectObjectsShared(frame, learned, p, true);
    if (i > 0) search.push_back(msSinceWall(t0));
    t0 = Wall::now();
    for (const auto& o : objects) {
      cv::matchTemplate(frame, o.bgr, out, cv::TM_CCOEFF_NORMED);
      double mx;
      cv::Point loc;
      cv::minMaxLoc(out, nullptr, &mx, nullptr, &loc);
    }
    if (i > 0) base.push_back(msSinceWall(t0));
  }
  FrameSpeedReport f;
  f.set_width(static_cast<uint32_t>(frame.cols));
  f.set_height(static_cast<uint32_t>(frame.rows));
  f.set_objects(static_cast<uint32_t>(objects.size()));
  f.set_ms_per_frame(median(search));
  f.set_baseline_ms(median(base));
  f.set_ratio_to_baseline(f.baseline_ms() > 0 ? f.ms_per_frame() / f.baseline_ms() : 0);
  f.set_repetitions(static_cast<uint32_t>(reps));
  f.set_threads(static_cast<uint32_t>(cv::getNumThreads()));
  return f;
}

}  // namespace apprentice::vision
