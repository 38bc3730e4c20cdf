// Learning a new object from a demonstration (thesis 6.3.1): image differencing of a view
// without and with the object, an automatic threshold search, and erode-dilate-erode that
// fills from the original image.
#pragma once
#include <opencv2/core.hpp>

namespace apprentice::vision {

struct ObjectLearningParams {
  int theta_min = 1, theta_max = 150;  ///< thresholds tried (6.3.1: every theta from 1 to 150)
  /// Weight of the size penalty. The thesis adds a penalty "linearly proportional to the
  /// number of pixels", to reject thresholds that leave too few pixels; we read it as a
  /// penalty that grows as the kept fraction shrinks: lambda * min_fraction / kept_fraction.
  double lambda = 0.1;
  double min_fraction = 0.005;         ///< smallest object, as a fraction of the image
  int morph_px = 2;                    ///< radius of the erode/dilate structuring element
};

struct LearnedObjectImage {
  cv::Mat mask;      ///< CV_8U, 255 on the object
  cv::Mat object;    ///< the scene's pixels on the mask, black elsewhere
  int theta = 0;     ///< chosen threshold, grey levels
  double score = 0;  ///< its score (lower is better)
  cv::Rect box;      ///< mask extent
};

/// Spatial variance score of a binary mask: (var_x + var_y) / (W^2 + H^2) plus the size
/// penalty. Infinite for an empty mask.
double differencingScore(const cv::Mat& mask, const ObjectLearningParams& params);

/// Segments the object placed between `background` and `scene` (same size, 8-bit, 1 or 3
/// channels). Throws Error when the images differ in size or type, or nothing changed.
LearnedObjectImage learnObjectFromDifference(const cv::Mat& background, const cv::Mat& scene,
                                             const ObjectLearningParams& params = {});

}  // namespace apprentice::vision
