// `apprentice vision bench`: Table 3.1 on a generated CODID-like benchmark (every method
// searches every object in every test image, thesis 3.5.3) and the speed of one search
// against OpenCV's template matching in the same run. The images come from a
// BenchmarkSource the caller gives (the CLI passes the renderer of sim/camera), so this
// library needs no simulator.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/vision/detection_benchmark.h"
#include "proto/vision_report.pb.h"

namespace apprentice::vision {

/// A benchmark's images: one training image per object and the labelled test scenes.
struct DetectionBenchmark {
  std::vector<BenchObject> objects;  ///< the objects to find, in box order
  std::vector<BenchScene> scenes;    ///< test images, each arrangement under two lightings
  int width_px = 0;                  ///< width of the test images (pixels)
  int height_px = 0;                 ///< height of the test images (pixels)
};

/// The benchmark of `seed` with `arrangements` arrangements. Throws apprentice::Error when it
/// cannot be made (e.g. missing textures).
using BenchmarkSource = std::function<DetectionBenchmark(uint64_t seed, int arrangements)>;

/// The settings of `vision bench`; runVisionBenchmark() checks them.
struct VisionBenchOptions {
  uint64_t seed = 1;             ///< benchmark seed (arrangements, poses, noise), at most 2^32 - 1
  int arrangements = 20;         ///< arrangements, two images each, in [1, 500]
  std::vector<std::string> methods;  ///< of benchMethodNames(); empty: all
  int speed_repetitions = 21;    ///< repetitions of the speed measurement, in [1, 10000]
  int window_px = 30;            ///< search window side of the histogram methods (even, [8, 200]); stride half
  /// Vector width of the search kernels: auto (the widest this CPU runs), sse2, avx2 or
  /// avx512; the results are the same. Sets it for the whole process.
  std::string simd = "auto";
  /// "WxH" (e.g. 640x480): also search one frame of that size (a mosaic of the first four test
  /// images, resized) for all objects at once against matchTemplate (measureFrameSpeed).
  /// Empty: no frame measurement. Each side in [64, 4096].
  std::string frame_size;
};

/// The frame of `size` that --frame-size searches: the benchmark's first four test images as a
/// 2 x 2 mosaic (repeated when there are fewer), resized to size.
cv::Mat benchmarkFrame(const DetectionBenchmark& benchmark, cv::Size size);

/// Parses "WxH" (each side 64 to 4096 pixels); throws apprentice::Error naming --frame-size.
cv::Size parseFrameSize(const std::string& text);

/// Runs every method on the benchmark and measures the speed of one 6d search at these
/// settings (N = 130) and at the thesis's (N = 80, 40 px windows). Throws apprentice::Error
/// naming the option (as the command line spells it) when one is out of range.
VisionBenchReport runVisionBenchmark(const VisionBenchOptions& options, const BenchmarkSource& source);

}  // namespace apprentice::vision
