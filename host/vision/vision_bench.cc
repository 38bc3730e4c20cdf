#include "host/vision/vision_bench.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "host/vision/cluster_scheme.h"

namespace apprentice::vision {
namespace {

void setSimd(const std::string& simd) {
  int level = -1;
  if (simd == "sse2") level = 0;
  else if (simd == "avx2") level = 1;
  else if (simd == "avx512") level = 2;
  else if (simd != "auto") throw Error("--simd must be auto, sse2, avx2 or avx512, not '" + simd + "'");
  detail::setSearchSimdLevel(level);
}

}  // namespace

cv::Mat benchmarkFrame(const DetectionBenchmark& b, cv::Size size) {
  if (b.scenes.empty()) throw Error("vision bench: no test images for a frame");
  const cv::Mat& first = b.scenes[0].bgr;
  cv::Mat mosaic(first.rows * 2, first.cols * 2, first.type());
  for (int k = 0; k < 4; ++k) {
    cv::Mat tile;
    cv::resize(b.scenes[size_t(k) % b.scenes.size()].bgr, tile, first.size());
    tile.copyTo(mosaic(cv::Rect((k % 2) * first.cols, (k / 2) * first.rows, first.cols, first.rows)));
  }
  cv::Mat frame;
  cv::resize(mosaic, frame, size, 0, 0, cv::INTER_AREA);
  return frame;
}

cv::Size parseFrameSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 64 || w > 4096 || h < 64 ||
      h > 4096)
    throw Error("--frame-size must be WIDTHxHEIGHT, each 64 to 4096 pixels (e.g. 640x480), not '" + text + "'");
  return {w, h};
}

VisionBenchReport runVisionBenchmark(const VisionBenchOptions& o, const BenchmarkSource& source) {
  if (o.seed > UINT32_MAX) throw Error("--seed must be at most " + std::to_string(UINT32_MAX));
  if (o.arrangements < 1 || o.arrangements > 500) throw Error("--arrangements must be in [1, 500]");
  if (o.speed_repetitions < 1 || o.speed_repetitions > 10000) throw Error("--speed-reps must be in [1, 10000]");
  if (o.window_px < 8 || o.window_px % 2 || o.window_px > 200)
    throw Error("--window must be an even number of pixels in [8, 200]");
  setSimd(o.simd);
  const cv::Size frame_size = o.frame_size.empty() ? cv::Size() : parseFrameSize(o.frame_size);
  const std::vector<std::string> methods = o.methods.empty() ? benchMethodNames() : o.methods;
  for (const auto& m : methods) {
    const auto& all = benchMethodNames();
    if (std::find(all.begin(), all.end(), m) == all.end()) throw Error("--methods: unknown method '" + m + "'");
  }
  if (!source) throw Error("vision bench: no benchmark source");
  const DetectionBenchmark b = source(o.seed, o.arrangements);
  if (b.objects.empty() || b.scenes.empty()) throw Error("vision bench: the benchmark has no objects or no images");
  VisionBenchReport r;
  for (const auto& m : methods) *r.add_rows() = runDetectionBenchmark(m, b.objects, b.scenes, o.seed, o.window_px);
  // Speed of one search against a baseline in the same run: at the benchmark's settings
  // (6d default N = 130, window_px) and at the thesis's (N = 80, 40 px windows).
  struct Config { std::string name; int window, clusters; };
  for (const Config& c : {Config{"6d N=130 window " + std::to_string(o.window_px), o.window_px, 130},
                          Config{"6d N=80 window 40 (thesis)", 40, 80}}) {
    SearchSpeedReport* s = r.add_speed();
    *s = measureSearchSpeed(b.objects[0], b.scenes[0].bgr, o.speed_repetitions, "6d", c.window, c.clusters);
    s->set_config(c.name);
  }
  if (!frame_size.empty())
    *r.mutable_frame() = measureFrameSpeed(b.objects, benchmarkFrame(b, frame_size), o.speed_repetitions, 40, o.seed);
  r.set_seed(static_cast<uint32_t>(o.seed));
  r.set_window_px(static_cast<uint32_t>(o.window_px));
  r.set_images(static_cast<uint32_t>(b.scenes.size()));
  r.set_width(static_cast<uint32_t>(b.width_px));
  r.set_height(static_cast<uint32_t>(b.height_px));
  return r;
}

}  // namespace apprentice::vision
