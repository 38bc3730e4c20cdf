// Image descriptors of receptive field cooccurrence histograms (thesis 3.4.1): normalized r, g,
// gradient magnitude and Laplacian of the Gaussian-smoothed intensity or colour channels.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "proto/vision.pb.h"

namespace apprentice::vision {

/// One descriptor channel: what is computed (kind), on which image (source), at which scale.
struct DescriptorChannel {
  enum class Kind { kNormalizedColor, kGradientMagnitude, kLaplacian, kIntensity };
  enum class Source { kIntensity, kR, kG };
  Kind kind = Kind::kNormalizedColor;
  Source source = Source::kR;
  /// Standard deviation of the Gaussian L = g * f, pixels (ignored for normalized colour).
  double sigma_px = 0.0;
  bool operator==(const DescriptorChannel& o) const {
    return kind == o.kind && source == o.source && sigma_px == o.sigma_px;
  }
};

/// A combination of descriptors (a row of Table 3.1) plus the histogram parameters that the
/// thesis tied to it: N cluster centres and d_max.
struct DescriptorSpec {
  std::string name;                       ///< method name or the channel list as written
  std::vector<DescriptorChannel> channels;
  int default_clusters = 80;              ///< N (130 for 10-D, section 3.5.3)
  int default_d_max_px = 10;              ///< d_max (0 for the plain colour histogram)
  /// True when a channel uses normalized r or g, i.e. a colour image is required.
  bool needsColor() const;
};

/// The method names of Table 3.1: color-histogram, cch, 4d, 5d-gradient,
/// 5d-laplacian, 6d, 10d; plus `gray` (intensity only: I, |grad L| s=1,2,4, lap L s=2,4)
/// for grayscale images.
const std::vector<std::string>& descriptorMethodNames();

/// Parses a method name or a comma-separated channel list such as "r,g,grad-r@2,lap-i@4"
/// (tokens r, g, i@s, grad-i@s, grad-r@s, grad-g@s, grad-rg@s, lap-i@s, lap-r@s, lap-g@s,
/// lap-rg@s). Throws Error naming the bad token.
DescriptorSpec parseDescriptorSpec(const std::string& text);

/// Computes all channels of spec on an 8-bit BGR (or 1-channel gray) image. Returns a
/// CV_32FC(D) image with every value in [0, 255]. Throws Error when the image is empty, not
/// 8-bit, or grayscale while the spec needs colour (`what` names the image in the message).
cv::Mat computeDescriptors(const cv::Mat& image, const DescriptorSpec& spec,
                           const std::string& what = "image");

/// True when the image carries no colour: one channel, or B == G == R everywhere.
bool isGrayscale(const cv::Mat& image);

/// Conversions to and from the model's proto representation.
void toProto(const DescriptorChannel& c, DescriptorChannelSpec* p);
DescriptorChannel fromProto(const DescriptorChannelSpec& p);

}  // namespace apprentice::vision
