// A learned object (thesis 3.5.2): its descriptor combination, cluster scheme, cooccurrence
// histogram of the training image (one histogram per object, 3.3.4), the nine-subwindow
// histograms for the integral-image search (3.4.3) and SIFT features for verification (6.3.3).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "host/vision/cluster_scheme.h"
#include "host/vision/cooccurrence_histogram.h"
#include "host/vision/descriptors.h"
#include "proto/vision.pb.h"

namespace apprentice::vision {

/// Training choices; defaults are the thesis's (N from the spec, alpha = 1.5, d_max from the
/// spec = 10, or 0 for the colour histogram).
struct TrainOptions {
  int clusters = 0;          ///< N; 0 = the spec's default (80, or 130 for 10-D)
  int d_max_px = -1;         ///< -1 = the spec's default
  double alpha = 1.5;
  uint64_t seed = 1;         ///< K-means initialization
  bool with_sift = true;     ///< extract SIFT features for verification
  double metres_per_pixel = 0.0;  ///< object face size per training pixel, 0 = unknown
  /// Pixels within this distance of the mask's border are left out of the cluster scheme and
  /// the histogram: their smoothed descriptors mix in the black background of a segmented
  /// training image, which no scene shows. -1 = ceil(largest sigma), at most 3 px.
  int border_erode_px = -1;
};

/// The erosion trainObject applies for a spec (see TrainOptions::border_erode_px).
int borderErodePx(const DescriptorSpec& spec, int requested);

/// Description of one learned object. Immutable after training or loading.
struct LearnedObject {
  std::string name;
  DescriptorSpec spec;
  ClusterScheme scheme;
  int d_max_px = 10;
  std::vector<float> histogram;                  ///< folded, normalized to sum 1
  std::vector<std::vector<float>> sub_histograms;  ///< 9, row-major 3x3, each normalized
  cv::Size train_size;                           ///< training image size, px
  cv::Rect box;                                  ///< object extent in the training image, px
  std::vector<cv::KeyPoint> sift_keypoints;      ///< training-image coordinates
  cv::Mat sift_descriptors;                      ///< one CV_32F row per keypoint
  double metres_per_pixel = 0.0;

  CooccurrenceLayout layout() const { return CooccurrenceLayout(scheme.clusters(), d_max_px); }
  /// Quantizes an image with this object's scheme (kBackgroundLabel where unlike the object).
  cv::Mat quantize(const cv::Mat& image, const std::string& what = "image") const;
};

/// Learns an object from one image; `mask` (CV_8U, non-zero = object; empty = whole image).
/// Throws Error when the image or mask is unusable (empty, grayscale for a colour spec, mask
/// of another size, fewer object pixels than clusters).
LearnedObject trainObject(const cv::Mat& image, const cv::Mat& mask, const std::string& name,
                          const DescriptorSpec& spec, const TrainOptions& options = {});

/// Histogram of a quantized training image over its object pixels, plus its 3x3 sub-blocks.
void objectHistograms(const cv::Mat& labels, const CooccurrenceLayout& layout, cv::Rect box,
                      std::vector<float>& histogram, std::vector<std::vector<float>>& subs);

/// Learns several objects over one shared cluster scheme (3.3.2: "an image only has to be
/// quantized once"): K-means over the pixels of all training images, then each object's
/// histograms. images, masks (may be empty) and names run in parallel.
std::vector<LearnedObject> trainObjectsShared(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks,
                                              const std::vector<std::string>& names, const DescriptorSpec& spec,
                                              const TrainOptions& options = {});

ObjectModel toProto(const LearnedObject& o);
/// Validates every field; throws Error naming the field at fault.
LearnedObject fromProto(const ObjectModel& m);

/// readProtoFile + fromProto; errors name the path.
LearnedObject loadObject(const std::string& path);
void saveObject(const std::string& path, const LearnedObject& o);

}  // namespace apprentice::vision
