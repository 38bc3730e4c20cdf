#include "host/grasp/handling_segmentation.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace apprentice::grasp {
namespace {

double distance(const link::Pose& a, const link::Pose& b) {
  return std::sqrt((a.x_m() - b.x_m()) * (a.x_m() - b.x_m()) + (a.y_m() - b.y_m()) * (a.y_m() - b.y_m()) +
                   (a.z_m() - b.z_m()) * (a.z_m() - b.z_m()));
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * (v.size() - 1) + 0.5))];
}

}  // namespace

double handClosure_m(const link::GloveSample& f) {
  if (f.sensors_size() != 4) throw Error("glove frame with " + std::to_string(f.sensors_size()) + " sensors (4 expected)");
  return (distance(f.sensors(1), f.sensors(0)) + distance(f.sensors(2), f.sensors(0)) +
          distance(f.sensors(3), f.sensors(0))) / 3.0;
}

std::vector<Handling> segmentHandlings(const GloveRecording& rec, const HandlingOptions& o) {
  if (!(rec.rate_hz() > 0)) throw Error("glove recording: rate_hz must be positive");
  if (!(o.smoothing_s >= 0 && o.min_hold_s >= 0 && o.min_open_s >= 0 && o.max_release_rise_m > 0 && o.min_lift_m >= 0 &&
        o.min_contrast_m > 0 && o.close_fraction > 0 &&
        o.close_fraction < o.open_fraction && o.open_fraction < 1 && o.grasp_window_s > 0))
    throw Error("handling segmentation: options out of range");
  const int n = rec.frames_size();
  std::vector<Handling> out;
  if (n < 3) return out;
  std::vector<double> raw(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) raw[size_t(i)] = handClosure_m(rec.frames(i));
  const int half = std::max(0, int(std::lround(o.smoothing_s * rec.rate_hz() / 2)));
  std::vector<double> c(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - half), b = std::min(n - 1, i + half);
    double s = 0;
    for (int k = a; k <= b; ++k) s += raw[size_t(k)];
    c[size_t(i)] = s / (b - a + 1);
  }
  const double lo = percentile(c, 0.10), hi = percentile(c, 0.90);
  if (hi - lo < o.min_contrast_m) return out;
  const double close_at = lo + o.close_fraction * (hi - lo), open_at = lo + o.open_fraction * (hi - lo);
  const int min_hold = int(std::lround(o.min_hold_s * rec.rate_hz()));
  const int window = int(std::lround(o.grasp_window_s * rec.rate_hz()));
  const int min_open = int(std::lround(o.min_open_s * rec.rate_hz()));
  // The back-of-hand sensor's height, smoothed as the closure is.
  std::vector<double> z(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - half), b = std::min(n - 1, i + half);
    double s = 0;
    for (int k = a; k <= b; ++k) s += rec.frames(k).sensors(0).z_m();
    z[size_t(i)] = s / (b - a + 1);
  }
  // A closed interval: closed at `close` (the closure fell under the close level), opened at
  // `open` (it rose over the open level); the hand began to open at `opening`, where the
  // closure last left the closed band before `open` (the height there is the release's: a
  // hand that opens slowly has often begun its retreat by the time it counts as open). An
  // interval joined from several closures keeps where the latest one closed (`last_close`).
  struct Span {
    int close, last_close, opening, open;
  };
  auto lifted = [&](const Span& s) {
    const auto [lo_z, hi_z] = std::minmax_element(z.begin() + s.close, z.begin() + s.opening + 1);
    return *hi_z - *lo_z >= o.min_lift_m;
  };
  // A hold carries an object: it lasts at least min_hold and the hand rises or sinks by at
  // least min_lift_m while closed. A closure as long that does neither held nothing (the
  // relaxed hand curled at rest, which opens as it lifts off): whatever closes next is a new
  // handling, however soon.
  auto isHold = [&](const Span& s) { return s.opening - s.close >= min_hold && lifted(s); };
  auto heldNothing = [&](const Span& s) { return s.opening - s.close >= min_hold && !lifted(s); };
  // An opening in the air: a hold that began to open well above where it last closed.
  auto releasedInTheAir = [&](const Span& s) {
    return isHold(s) && z[size_t(s.opening)] - z[size_t(s.last_close)] > o.max_release_rise_m;
  };
  // Closed intervals by hysteresis, the ones separated by a short opening or an opening in the
  // air joined, then the ones that are not holds dropped.
  std::vector<Span> spans;
  bool closed = false;
  int start = 0, opening = 0;
  for (int i = 0; i < n; ++i) {
    if (!closed && c[size_t(i)] < close_at) {
      closed = true;
      start = opening = i;
    } else if (closed) {
      if (c[size_t(i)] < close_at) opening = i;
      if (c[size_t(i)] > open_at) {
        closed = false;
        if (!spans.empty() && !heldNothing(spans.back()) &&
            (start - spans.back().open < min_open || releasedInTheAir(spans.back()))) {
          spans.back().last_close = start;
          spans.back().opening = opening;
          spans.back().open = i;
        } else {
          spans.push_back({start, start, opening, i});
        }
      }
    }
  }
  size_t last_open = 0;
  for (const Span& s : spans) {
    const int a = s.close, b = s.open;
    if (b - a < min_hold || !isHold(s)) continue;
    Handling h;
    h.close_index = size_t(a);
    h.open_index = size_t(b);
    h.close_us = rec.frames(a).time_us();
    h.open_us = rec.frames(b).time_us();
    h.grasp_start_index = std::max(last_open, h.close_index > size_t(window) ? h.close_index - size_t(window) : 0);
    out.push_back(h);
    last_open = h.open_index;
  }
  return out;
}

GloveRecording graspOf(const GloveRecording& rec, const Handling& h) {
  GloveRecording g;
  g.set_rate_hz(rec.rate_hz());
  g.set_user(rec.user());
  for (size_t i = h.grasp_start_index; i <= h.close_index && int(i) < rec.frames_size(); ++i)
    *g.add_frames() = rec.frames(int(i));
  return g;
}

}  // namespace apprentice::grasp
