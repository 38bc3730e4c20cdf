#include "host/vision/descriptors.h"

#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::vision {
namespace {

using Kind = DescriptorChannel::Kind;
using Source = DescriptorChannel::Source;

// Gains that map the scale-normalized responses (sigma * |grad L|, sigma^2 * lap L) of the
// [0, 255] source images onto [0, 255]. Normalized colour channels span a much narrower range
// than intensity (r, g of real objects mostly lie within 0.2..0.5), hence the larger gain: an
// edge between typical object colours then spans a good part of [0, 255], and the derivative
// channels weigh like the colour channels in the Euclidean cluster distance (3.4.2). Gain 8
// was chosen on benchmark seed 1 (4 and 6 gave 88/68 and 82/77 % for 6-D); see docs/vision.md.
constexpr double kIntensityGain = 2.0;
constexpr double kColorGain = 8.0;

DescriptorChannel ch(Kind k, Source s, double sigma) { return DescriptorChannel{k, s, sigma}; }

std::vector<DescriptorChannel> rg() {
  return {ch(Kind::kNormalizedColor, Source::kR, 0), ch(Kind::kNormalizedColor, Source::kG, 0)};
}
void addRg(std::vector<DescriptorChannel>& v, Kind k, double sigma) {
  v.push_back(ch(k, Source::kR, sigma));
  v.push_back(ch(k, Source::kG, sigma));
}

DescriptorSpec named(const std::string& name) {
  DescriptorSpec s;
  s.name = name;
  if (name == "color-histogram") {
    s.channels = rg();
    s.default_d_max_px = 0;  // d_max = 0: a plain (quantized) colour histogram (3.5)
  } else if (name == "cch") {
    s.channels = rg();
  } else if (name == "4d") {
    s.channels = rg();
    addRg(s.channels, Kind::kLaplacian, 2);
  } else if (name == "5d-gradient") {
    for (double sg : {1.0, 2.0, 4.0}) s.channels.push_back(ch(Kind::kGradientMagnitude, Source::kIntensity, sg));
    addRg(s.channels, Kind::kGradientMagnitude, 2);
  } else if (name == "5d-laplacian") {
    for (double sg : {1.0, 2.0, 4.0}) s.channels.push_back(ch(Kind::kLaplacian, Source::kIntensity, sg));
    addRg(s.channels, Kind::kLaplacian, 2);
  } else if (name == "6d") {
    s.channels = rg();
    addRg(s.channels, Kind::kGradientMagnitude, 2);
    addRg(s.channels, Kind::kLaplacian, 2);
    // The thesis used N = 80 for 6-D; on the generated benchmark 6-D, like the thesis's 10-D,
    // needs more (seed 1: 87.0/79.0 % with 80, 91.5/80.5 % with 130).
    s.default_clusters = 130;
  } else if (name == "10d") {
    s.channels = rg();
    for (double sg : {2.0, 4.0}) {
      addRg(s.channels, Kind::kGradientMagnitude, sg);
      addRg(s.channels, Kind::kLaplacian, sg);
    }
    s.default_clusters = 130;  // "the 10-dimensional one required 130 cluster-centers" (3.5.3)
  } else if (name == "gray") {
    s.channels.push_back(ch(Kind::kIntensity, Source::kIntensity, 1));
    for (double sg : {1.0, 2.0, 4.0}) s.channels.push_back(ch(Kind::kGradientMagnitude, Source::kIntensity, sg));
    for (double sg : {2.0, 4.0}) s.channels.push_back(ch(Kind::kLaplacian, Source::kIntensity, sg));
  } else {
    s.channels.clear();
    s.name.clear();
  }
  return s;
}

double parseSigma(const std::string& tok, const std::string& rest) {
  if (rest.empty()) throw Error("descriptor token '" + tok + "' needs a scale, e.g. '" + tok + "@2'");
  try {
    size_t used = 0;
    double s = std::stod(rest, &used);
    if (used != rest.size() || !(s > 0) || s > 32) throw std::invalid_argument("range");
    return s;
  } catch (const std::exception&) {
    throw Error("descriptor token '" + tok + "': scale '" + rest + "' must be a number in (0, 32]");
  }
}

}  // namespace

bool DescriptorSpec::needsColor() const {
  for (const auto& c : channels)
    if (c.kind == Kind::kNormalizedColor || c.source != Source::kIntensity) return true;
  return false;
}

const std::vector<std::string>& descriptorMethodNames() {
  static const std::vector<std::string> names = {"color-histogram", "cch", "4d", "5d-gradient",
                                                 "5d-laplacian", "6d", "10d", "gray"};
  return names;
}

DescriptorSpec parseDescriptorSpec(const std::string& text) {
  DescriptorSpec s = named(text);
  if (!s.channels.empty()) return s;
  s.name = text;
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    if (tok.empty()) continue;
    std::string head = tok, rest;
    auto at = tok.find('@');
    if (at != std::string::npos) { head = tok.substr(0, at); rest = tok.substr(at + 1); }
    if (head == "r" && rest.empty()) { s.channels.push_back(ch(Kind::kNormalizedColor, Source::kR, 0)); continue; }
    if (head == "g" && rest.empty()) { s.channels.push_back(ch(Kind::kNormalizedColor, Source::kG, 0)); continue; }
    if (head == "i") { s.channels.push_back(ch(Kind::kIntensity, Source::kIntensity, parseSigma(tok, rest))); continue; }
    auto dash = head.find('-');
    if (dash == std::string::npos) throw Error("unknown descriptor token '" + tok + "' in spec '" + text + "'");
    std::string op = head.substr(0, dash), src = head.substr(dash + 1);
    Kind k;
    if (op == "grad") k = Kind::kGradientMagnitude;
    else if (op == "lap") k = Kind::kLaplacian;
    else throw Error("unknown descriptor operator '" + op + "' in token '" + tok + "' (grad or lap)");
    double sigma = parseSigma(tok, rest);
    if (src == "i") s.channels.push_back(ch(k, Source::kIntensity, sigma));
    else if (src == "r") s.channels.push_back(ch(k, Source::kR, sigma));
    else if (src == "g") s.channels.push_back(ch(k, Source::kG, sigma));
    else if (src == "rg") addRg(s.channels, k, sigma);
    else throw Error("unknown descriptor source '" + src + "' in token '" + tok + "' (i, r, g or rg)");
  }
  if (s.channels.empty()) {
    std::string all;
    for (auto& n : descriptorMethodNames()) all += (all.empty() ? "" : ", ") + n;
    throw Error("descriptor spec '" + text + "' names no descriptors (methods: " + all + ")");
  }
  if (s.channels.size() > 16) throw Error("descriptor spec '" + text + "' has more than 16 channels");
  return s;
}

bool isGrayscale(const cv::Mat& image) {
  if (image.channels() == 1) return true;
  if (image.channels() < 3) return false;
  std::vector<cv::Mat> p;
  cv::split(image, p);
  return cv::countNonZero(p[0] != p[1]) == 0 && cv::countNonZero(p[1] != p[2]) == 0;
}

cv::Mat computeDescriptors(const cv::Mat& image, const DescriptorSpec& spec, const std::string& what) {
  if (image.empty()) throw Error(what + " is empty");
  if (image.depth() != CV_8U) throw Error(what + " is not an 8-bit image");
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)
    throw Error(what + " has " + std::to_string(image.channels()) + " channels (need 1, 3 or 4)");
  if (spec.channels.empty()) throw Error("descriptor spec '" + spec.name + "' has no channels");
  if (spec.needsColor() && isGrayscale(image))
    throw Error(what + " is grayscale but descriptors '" + spec.name +
                "' need colour (normalized r, g); use an intensity spec such as 'gray'");
  cv::Mat bgr;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4) cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  else bgr = image;
  cv::Mat f;
  bgr.convertTo(f, CV_32FC3);
  std::vector<cv::Mat> bgrp;
  cv::split(f, bgrp);
  cv::Mat sum = bgrp[0] + bgrp[1] + bgrp[2];
  // Source images on [0, 255]: intensity (R+G+B)/3 and r, g of section 3.3.1 times 255. Black
  // pixels (R+G+B = 0) get r = g = 1/3, the achromatic point.
  std::map<Source, cv::Mat> sources;
  auto source = [&](Source s) -> const cv::Mat& {
    auto it = sources.find(s);
    if (it != sources.end()) return it->second;
    cv::Mat out;
    if (s == Source::kIntensity) {
      out = sum / 3.0f;
    } else {
      const cv::Mat& num = s == Source::kR ? bgrp[2] : bgrp[1];
      cv::Mat safe;
      cv::max(sum, 1e-3f, safe);
      cv::divide(num, safe, out, 255.0);
      out.setTo(255.0f / 3.0f, sum < 0.5f);
    }
    return sources.emplace(s, out).first->second;
  };
  std::map<std::pair<Source, double>, cv::Mat> smoothed;
  auto smooth = [&](Source s, double sigma) -> const cv::Mat& {
    auto key = std::make_pair(s, sigma);
    auto it = smoothed.find(key);
    if (it != smoothed.end()) return it->second;
    cv::Mat out;
    if (sigma > 0) cv::GaussianBlur(source(s), out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
    else out = source(s);
    return smoothed.emplace(key, out).first->second;
  };
  std::vector<cv::Mat> planes;
  for (const auto& c : spec.channels) {
    cv::Mat out;
    const double gain = c.source == Source::kIntensity ? kIntensityGain : kColorGain;
    switch (c.kind) {
      case Kind::kNormalizedColor: out = source(c.source).clone(); break;
      case Kind::kIntensity: out = smooth(c.source, c.sigma_px).clone(); break;
      case Kind::kGradientMagnitude: {
        cv::Mat lx, ly;  // central differences of L = g * f
        const cv::Mat& L = smooth(c.source, c.sigma_px);
        cv::Sobel(L, lx, CV_32F, 1, 0, 3, 0.125, 0, cv::BORDER_REFLECT);
        cv::Sobel(L, ly, CV_32F, 0, 1, 3, 0.125, 0, cv::BORDER_REFLECT);
        cv::magnitude(lx, ly, out);  // |grad L| = sqrt(Lx^2 + Ly^2)
        out *= gain * c.sigma_px;
        break;
      }
      case Kind::kLaplacian: {
        const cv::Mat& L = smooth(c.source, c.sigma_px);
        cv::Laplacian(L, out, CV_32F, 1, 1.0, 0, cv::BORDER_REFLECT);  // Lxx + Lyy
        out = out * (gain * c.sigma_px * c.sigma_px) + 127.5;
        break;
      }
    }
    cv::min(out, 255.0f, out);
    cv::max(out, 0.0f, out);
    planes.push_back(out);
  }
  cv::Mat merged;
  cv::merge(planes, merged);
  return merged;
}

void toProto(const DescriptorChannel& c, DescriptorChannelSpec* p) {
  p->set_kind(static_cast<DescriptorChannelSpec::Kind>(static_cast<int>(c.kind)));
  p->set_source(static_cast<DescriptorChannelSpec::Source>(static_cast<int>(c.source)));
  p->set_sigma_px(c.sigma_px);
}

DescriptorChannel fromProto(const DescriptorChannelSpec& p) {
  DescriptorChannel c;
  if (p.kind() < 0 || p.kind() > 3) throw Error("model channel kind " + std::to_string(p.kind()) + " unknown");
  if (p.source() < 0 || p.source() > 2) throw Error("model channel source " + std::to_string(p.source()) + " unknown");
  if (!(p.sigma_px() >= 0) || p.sigma_px() > 32) throw Error("model channel sigma_px out of range");
  c.kind = static_cast<Kind>(static_cast<int>(p.kind()));
  c.source = static_cast<Source>(static_cast<int>(p.source()));
  c.sigma_px = p.sigma_px();
  if (c.kind != Kind::kNormalizedColor && c.kind != Kind::kIntensity && c.sigma_px <= 0)
    throw Error("model channel needs sigma_px > 0");
  return c;
}

}  // namespace apprentice::vision
