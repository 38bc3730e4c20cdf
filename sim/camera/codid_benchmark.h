// A tabletop detection benchmark modelled on CODID (thesis 3.5.1): ten objects to find (three
// of them similar mugs) and four distractors, textures cut from real photographs (OpenCV's
// sample images), arranged on textured cloth with occlusion, vertical-axis and in-plane
// rotation and scale changes, each arrangement under two lightings; one training image per
// object and the bounding boxes. Seedable: any seed gives a fresh held-out set.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/camera/pinhole_renderer.h"

namespace apprentice::sim::camera {

struct CodidOptions {
  uint64_t seed = 1;
  int arrangements = 20;   ///< CODID: 20 (40 images with the two lightings)
  int width_px = 320, height_px = 200;
  std::string texture_dir = "/usr/share/doc/opencv-doc/examples/data";
};

/// The bounding box of an object's visible pixels in a test image.
struct LabelledBox {
  std::string name;
  cv::Rect box;
  int visible_px = 0;
};

struct TrainingImage {
  std::string name;
  cv::Mat bgr;    ///< object alone on black, training lighting
  cv::Mat mask;   ///< CV_8U, 255 on the object
};

struct TestImage {
  int arrangement = 0;
  int lighting = 0;                 ///< 0 = as in training, 1 = changed
  cv::Mat bgr;
  std::vector<LabelledBox> targets; ///< the ten objects to find, in training order
};

struct CodidBenchmark {
  std::vector<TrainingImage> training;  ///< ten
  std::vector<TestImage> tests;         ///< arrangements x 2
  std::vector<std::string> distractors;
  PinholeCamera camera;
};

/// The 14 object prototypes (textures loaded from texture_dir, poses unset); the first ten
/// are the targets. Throws std::runtime_error naming a missing texture file.
std::vector<TexturedObject> codidObjects(const std::string& texture_dir);

/// Generates the benchmark. Throws std::runtime_error when textures are missing.
CodidBenchmark generateCodid(const CodidOptions& options);

}  // namespace apprentice::sim::camera
