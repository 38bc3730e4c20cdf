#include "host/vision/object_model.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/files.h"
#include "host/vision/sift_verifier.h"

namespace apprentice::vision {

cv::Mat LearnedObject::quantize(const cv::Mat& image, const std::string& what) const {
  return scheme.quantize(computeDescriptors(image, spec, what));
}

void objectHistograms(const cv::Mat& labels, const CooccurrenceLayout& layout, cv::Rect box,
                      std::vector<float>& histogram, std::vector<std::vector<float>>& subs) {
  histogram = cooccurrenceCounts(labels, layout, box);
  if (normalizeHistogram(histogram) <= 0) throw Error("object has no quantized pixel pairs");
  subs.assign(9, {});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int x0 = box.x + box.width * c / 3, x1 = box.x + box.width * (c + 1) / 3;
      const int y0 = box.y + box.height * r / 3, y1 = box.y + box.height * (r + 1) / 3;
      auto& h = subs[r * 3 + c];
      h = cooccurrenceCounts(labels, layout, cv::Rect(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0)));
      normalizeHistogram(h);
    }
}

int borderErodePx(const DescriptorSpec& spec, int requested) {
  if (requested >= 0) return requested;
  double s = 0;
  for (const auto& c : spec.channels) s = std::max(s, c.sigma_px);
  return std::min(3, static_cast<int>(std::ceil(s)));
}

namespace {
// The mask used for learning: eroded away from a real border, unless that leaves too little.
cv::Mat learningMask(const cv::Mat& mask, int erode_px, bool whole_image) {
  if (whole_image || erode_px <= 0) return mask;
  cv::Mat e;
  cv::erode(mask, e, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * erode_px + 1, 2 * erode_px + 1)));
  return cv::countNonZero(e) >= cv::countNonZero(mask) / 3 ? e : mask;
}
}  // namespace

LearnedObject trainObject(const cv::Mat& image, const cv::Mat& mask_in, const std::string& name,
                          const DescriptorSpec& spec, const TrainOptions& opt) {
  if (image.empty()) throw Error("training image of '" + name + "' is empty");
  if (image.cols < 8 || image.rows < 8)
    throw Error("training image of '" + name + "' is " + std::to_string(image.cols) + "x" +
                std::to_string(image.rows) + " px; at least 8x8 needed");
  cv::Mat mask;
  if (mask_in.empty()) {
    mask = cv::Mat(image.size(), CV_8U, cv::Scalar(255));
  } else {
    if (mask_in.size() != image.size())
      throw Error("mask of '" + name + "' is " + std::to_string(mask_in.cols) + "x" + std::to_string(mask_in.rows) +
                  ", the image " + std::to_string(image.cols) + "x" + std::to_string(image.rows));
    if (mask_in.channels() == 1) mask = mask_in;
    else cv::cvtColor(mask_in, mask, mask_in.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    if (mask.depth() != CV_8U) throw Error("mask of '" + name + "' is not 8-bit");
    mask = mask > 0;
  }
  LearnedObject o;
  o.name = name;
  o.spec = spec;
  o.d_max_px = opt.d_max_px >= 0 ? opt.d_max_px : spec.default_d_max_px;
  const int n = opt.clusters > 0 ? opt.clusters : spec.default_clusters;
  cv::Mat desc = computeDescriptors(image, spec, "training image of '" + name + "'");
  const cv::Mat inner = learningMask(mask, borderErodePx(spec, opt.border_erode_px), mask_in.empty());
  o.scheme = ClusterScheme::train({desc}, {inner}, n, opt.alpha, opt.seed);
  // The training image is quantized like a search image, so its histogram counts what a
  // search will count; only mask pixels take part (the "non-black pixels" of 3.5.2).
  cv::Mat labels = o.scheme.quantize(desc, inner);
  o.box = cv::boundingRect(mask);
  o.train_size = image.size();
  objectHistograms(labels, o.layout(), o.box, o.histogram, o.sub_histograms);
  o.metres_per_pixel = opt.metres_per_pixel;
  if (opt.with_sift) extractSift(image, mask, o.sift_keypoints, o.sift_descriptors);
  return o;
}

std::vector<LearnedObject> trainObjectsShared(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks_in,
                                              const std::vector<std::string>& names, const DescriptorSpec& spec,
                                              const TrainOptions& opt) {
  if (images.empty() || images.size() != names.size()) throw Error("shared training: one name per image needed");
  std::vector<cv::Mat> descs, masks;
  for (size_t i = 0; i < images.size(); ++i) {
    const bool whole = !(i < masks_in.size() && !masks_in[i].empty());
    cv::Mat m = whole ? cv::Mat(images[i].size(), CV_8U, cv::Scalar(255)) : cv::Mat(masks_in[i] > 0);
    if (m.size() != images[i].size()) throw Error("shared training: mask of '" + names[i] + "' differs in size");
    masks.push_back(learningMask(m, borderErodePx(spec, opt.border_erode_px), whole));
    descs.push_back(computeDescriptors(images[i], spec, "training image of '" + names[i] + "'"));
  }
  const int n = opt.clusters > 0 ? opt.clusters : spec.default_clusters;
  ClusterScheme scheme = ClusterScheme::train(descs, masks, n, opt.alpha, opt.seed, 40000);
  std::vector<LearnedObject> out;
  for (size_t i = 0; i < images.size(); ++i) {
    LearnedObject o;
    o.name = names[i];
    o.spec = spec;
    o.scheme = scheme;
    o.d_max_px = opt.d_max_px >= 0 ? opt.d_max_px : spec.default_d_max_px;
    o.box = cv::boundingRect(masks[i]);
    o.train_size = images[i].size();
    objectHistograms(scheme.quantize(descs[i], masks[i]), o.layout(), o.box, o.histogram, o.sub_histograms);
    o.metres_per_pixel = opt.metres_per_pixel;
    if (opt.with_sift) extractSift(images[i], masks[i], o.sift_keypoints, o.sift_descriptors);
    out.push_back(std::move(o));
  }
  return out;
}

ObjectModel toProto(const LearnedObject& o) {
  ObjectModel m;
  m.set_name(o.name);
  m.set_descriptor_spec(o.spec.name);
  for (const auto& c : o.spec.channels) toProto(c, m.add_channels());
  o.scheme.toProto(m.mutable_clusters());
  m.set_d_max_px(o.d_max_px);
  for (float v : o.histogram) m.add_histogram(v);
  for (const auto& h : o.sub_histograms)
    for (float v : h) m.add_sub_histograms(v);
  m.set_train_width_px(o.train_size.width);
  m.set_train_height_px(o.train_size.height);
  m.set_box_x_px(o.box.x);
  m.set_box_y_px(o.box.y);
  m.set_box_w_px(o.box.width);
  m.set_box_h_px(o.box.height);
  auto* s = m.mutable_sift();
  s->set_descriptor_size(o.sift_descriptors.empty() ? 128 : o.sift_descriptors.cols);
  for (const auto& k : o.sift_keypoints) {
    s->add_x_px(k.pt.x); s->add_y_px(k.pt.y); s->add_size_px(k.size);
    s->add_angle_deg(k.angle); s->add_response(k.response); s->add_octave(k.octave);
  }
  for (int r = 0; r < o.sift_descriptors.rows; ++r)
    for (int c = 0; c < o.sift_descriptors.cols; ++c) s->add_descriptors(o.sift_descriptors.at<float>(r, c));
  m.set_metres_per_pixel(o.metres_per_pixel);
  m.set_needs_color(o.spec.needsColor());
  return m;
}

LearnedObject fromProto(const ObjectModel& m) {
  LearnedObject o;
  o.name = m.name();
  if (m.channels_size() == 0) throw Error("model '" + m.name() + "': no descriptor channels");
  o.spec.name = m.descriptor_spec();
  for (const auto& c : m.channels()) o.spec.channels.push_back(fromProto(c));
  o.scheme = ClusterScheme::fromProto(m.clusters());
  if (o.scheme.dims() != static_cast<int>(o.spec.channels.size()))
    throw Error("model '" + m.name() + "': clusters.dims differs from the number of channels");
  if (m.d_max_px() > 64) throw Error("model '" + m.name() + "': d_max_px " + std::to_string(m.d_max_px()) + " > 64");
  o.d_max_px = static_cast<int>(m.d_max_px());
  const int bins = o.layout().bins();
  if (m.histogram_size() != bins)
    throw Error("model '" + m.name() + "': histogram has " + std::to_string(m.histogram_size()) +
                " bins, expected " + std::to_string(bins));
  o.histogram.assign(m.histogram().begin(), m.histogram().end());
  for (float v : o.histogram) if (!(v >= 0) || !std::isfinite(v)) throw Error("model '" + m.name() + "': histogram has a bad value");
  if (m.sub_histograms_size() != 9 * bins) throw Error("model '" + m.name() + "': sub_histograms must hold 9 histograms");
  o.sub_histograms.assign(9, std::vector<float>(bins));
  for (int i = 0; i < 9 * bins; ++i) {
    const float v = m.sub_histograms(i);
    if (!(v >= 0) || !std::isfinite(v)) throw Error("model '" + m.name() + "': sub_histograms has a bad value");
    o.sub_histograms[i / bins][i % bins] = v;
  }
  if (m.train_width_px() == 0 || m.train_height_px() == 0 || m.train_width_px() > 20000 || m.train_height_px() > 20000)
    throw Error("model '" + m.name() + "': train_width_px/train_height_px out of range");
  o.train_size = cv::Size(m.train_width_px(), m.train_height_px());
  o.box = cv::Rect(m.box_x_px(), m.box_y_px(), m.box_w_px(), m.box_h_px());
  if (o.box.area() <= 0 || (o.box & cv::Rect(cv::Point(), o.train_size)) != o.box)
    throw Error("model '" + m.name() + "': box lies outside the training image");
  const auto& s = m.sift();
  const int k = s.x_px_size();
  if (s.y_px_size() != k || s.size_px_size() != k || s.angle_deg_size() != k || s.response_size() != k ||
      s.octave_size() != k)
    throw Error("model '" + m.name() + "': sift keypoint fields differ in length");
  if (k > 0) {
    if (s.descriptor_size() != 128 || s.descriptors_size() != k * 128)
      throw Error("model '" + m.name() + "': sift.descriptors must hold 128 values per keypoint");
    o.sift_descriptors.create(k, 128, CV_32F);
    for (int i = 0; i < k * 128; ++i) o.sift_descriptors.ptr<float>()[i] = s.descriptors(i);
    for (int i = 0; i < k; ++i)
      o.sift_keypoints.emplace_back(cv::Point2f(s.x_px(i), s.y_px(i)), s.size_px(i), s.angle_deg(i), s.response(i), s.octave(i));
  }
  if (!(m.metres_per_pixel() >= 0) || !std::isfinite(m.metres_per_pixel()))
    throw Error("model '" + m.name() + "': metres_per_pixel must be >= 0");
  o.metres_per_pixel = m.metres_per_pixel();
  return o;
}

LearnedObject loadObject(const std::string& path) {
  ObjectModel m;
  readProtoFile(path, m);
  try {
    return fromProto(m);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

void saveObject(const std::string& path, const LearnedObject& o) { writeProtoFile(path, toProto(o)); }

}  // namespace apprentice::vision
