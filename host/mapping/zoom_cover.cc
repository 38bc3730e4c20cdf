#include "host/mapping/zoom_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "common/error.h"

namespace apprentice::mapping {
namespace {

void requireFov(const FieldOfView& fov, const char* what) {
  const std::pair<const char*, double> sides[] = {{"horizontal_rad", fov.horizontal_rad},
                                                  {"vertical_rad", fov.vertical_rad}};
  for (const auto& [name, v] : sides) {
    if (!(v > 0 && v < M_PI)) {
      std::ostringstream msg;
      msg << what << ": field of view " << name << " must be in (0, pi), got " << v;
      throw Error(msg.str());
    }
  }
}

void requirePositive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream msg;
    msg << "zoom: " << name << " must be > 0 and finite, got " << v;
    throw Error(msg.str());
  }
}

}  // namespace

FieldOfView fieldOfViewAtZoom(const FieldOfView& wide, double zoom) {
  requireFov(wide, "zoom");
  if (!(zoom >= 1) || !std::isfinite(zoom)) {
    std::ostringstream msg;
    msg << "zoom: zoom factor must be >= 1, got " << zoom;
    throw Error(msg.str());
  }
  return {2 * std::atan(std::tan(wide.horizontal_rad / 2) / zoom),
          2 * std::atan(std::tan(wide.vertical_rad / 2) / zoom)};
}

ViewDirection directionOfPixel(double u_px, double v_px, int width_px, int height_px,
                               const FieldOfView& fov, const ViewDirection& head) {
  requireFov(fov, "pixel direction");
  if (width_px <= 0 || height_px <= 0) {
    std::ostringstream msg;
    msg << "pixel direction: image width_px and height_px must be > 0, got " << width_px << " x "
        << height_px;
    throw Error(msg.str());
  }
  const double fx = (width_px / 2.0) / std::tan(fov.horizontal_rad / 2);
  const double fy = (height_px / 2.0) / std::tan(fov.vertical_rad / 2);
  // Right in the image is clockwise (negative pan), down is negative tilt.
  return {head.pan_rad - std::atan((u_px - width_px / 2.0) / fx),
          head.tilt_rad - std::atan((v_px - height_px / 2.0) / fy)};
}

std::vector<ZoomLocation> greedyZoomCover(const std::vector<ViewDirection>& hypotheses,
                                          const FieldOfView& fov, double border_fraction) {
  requireFov(fov, "zoom cover");
  if (!(border_fraction >= 0 && border_fraction < 0.5)) {
    std::ostringstream msg;
    msg << "zoom cover: border_fraction must be in [0, 0.5), got " << border_fraction;
    throw Error(msg.str());
  }
  const int n = static_cast<int>(hypotheses.size());
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(hypotheses[i].pan_rad) || !std::isfinite(hypotheses[i].tilt_rad)) {
      std::ostringstream msg;
      msg << "zoom cover: hypothesis " << i << " has a non-finite direction (pan "
          << hypotheses[i].pan_rad << ", tilt " << hypotheses[i].tilt_rad << ")";
      throw Error(msg.str());
    }
  }
  // The usable window, and a hair of slack so a hypothesis exactly on its edge counts.
  const double w = fov.horizontal_rad * (1 - 2 * border_fraction);
  const double h = fov.vertical_rad * (1 - 2 * border_fraction);
  const double eps = 1e-12 * std::max(1.0, std::max(w, h));

  // Candidate window edges: the left edge at some hypothesis's pan, the bottom edge at some
  // hypothesis's tilt, in ascending order (the tie-breaking order).
  std::vector<double> lefts, bottoms;
  for (const auto& d : hypotheses) {
    lefts.push_back(d.pan_rad);
    bottoms.push_back(d.tilt_rad);
  }
  std::sort(lefts.begin(), lefts.end());
  lefts.erase(std::unique(lefts.begin(), lefts.end()), lefts.end());
  std::sort(bottoms.begin(), bottoms.end());
  bottoms.erase(std::unique(bottoms.begin(), bottoms.end()), bottoms.end());

  std::vector<char> covered(n, 0);
  int left_to_cover = n;
  std::vector<ZoomLocation> out;
  while (left_to_cover > 0) {
    int best_count = 0;
    double best_left = 0, best_bottom = 0;
    for (double l : lefts) {
      for (double b : bottoms) {
        int count = 0;
        for (int i = 0; i < n; ++i) {
          const auto& d = hypotheses[i];
          count += !covered[i] && d.pan_rad >= l - eps && d.pan_rad <= l + w + eps &&
                   d.tilt_rad >= b - eps && d.tilt_rad <= b + h + eps;
        }
        if (count > best_count) best_count = count, best_left = l, best_bottom = b;
      }
    }
    // Some window always holds an uncovered hypothesis (the one at its own corner).
    ZoomLocation z;
    double min_pan = std::numeric_limits<double>::infinity(), max_pan = -min_pan;
    double min_tilt = min_pan, max_tilt = -min_pan;
    for (int i = 0; i < n; ++i) {
      const auto& d = hypotheses[i];
      if (!covered[i] && d.pan_rad >= best_left - eps && d.pan_rad <= best_left + w + eps &&
          d.tilt_rad >= best_bottom - eps && d.tilt_rad <= best_bottom + h + eps) {
        covered[i] = 1;
        --left_to_cover;
        z.hypotheses.push_back(i);
        min_pan = std::min(min_pan, d.pan_rad);
        max_pan = std::max(max_pan, d.pan_rad);
        min_tilt = std::min(min_tilt, d.tilt_rad);
        max_tilt = std::max(max_tilt, d.tilt_rad);
      }
    }
    // Centred on what it covers: the bounding box fits the window, so all stay in view.
    z.direction = {(min_pan + max_pan) / 2, (min_tilt + max_tilt) / 2};
    out.push_back(std::move(z));
  }
  return out;
}

double zoomForRange(double range_m, double object_size_m, double image_fraction,
                    double wide_horizontal_rad) {
  requirePositive(range_m, "range_m");
  requirePositive(object_size_m, "object_size_m");
  requirePositive(image_fraction, "image_fraction");
  if (image_fraction > 1) {
    std::ostringstream msg;
    msg << "zoom: image_fraction must be at most 1, got " << image_fraction;
    throw Error(msg.str());
  }
  if (!(wide_horizontal_rad > 0 && wide_horizontal_rad < M_PI)) {
    std::ostringstream msg;
    msg << "zoom: wide_horizontal_rad must be in (0, pi), got " << wide_horizontal_rad;
    throw Error(msg.str());
  }
  // fraction = size * zoom / (2 * range * tan(wide / 2)), solved for the zoom.
  const double zoom = 2 * range_m * std::tan(wide_horizontal_rad / 2) * image_fraction / object_size_m;
  return std::clamp(zoom, kMinZoom, kMaxZoom);
}

}  // namespace apprentice::mapping
