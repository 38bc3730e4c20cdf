#include "host/grasp/segmentation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "common/error.h"

namespace apprentice::grasp {
namespace {

constexpr int kSensors = 4;

Eigen::Vector3d pos(const link::GloveSample& f, int s) {
  const link::Pose& p = f.sensors(s);
  return {p.x_m(), p.y_m(), p.z_m()};
}

// Mean position of every sensor over frames [first, last].
std::vector<Eigen::Vector3d> means(const std::vector<link::GloveSample>& fr, size_t first, size_t last) {
  std::vector<Eigen::Vector3d> m(kSensors, Eigen::Vector3d::Zero());
  for (size_t t = first; t <= last; ++t)
    for (int s = 0; s < kSensors; ++s) m[static_cast<size_t>(s)] += pos(fr[t], s);
  for (auto& v : m) v /= static_cast<double>(last - first + 1);
  return m;
}

// Largest distance of any sensor in frame t from the given positions.
double strayFrom(const link::GloveSample& f, const std::vector<Eigen::Vector3d>& m) {
  double d = 0;
  for (int s = 0; s < kSensors; ++s) d = std::max(d, (pos(f, s) - m[static_cast<size_t>(s)]).norm());
  return d;
}

}  // namespace

const char* phaseName(StillHandSegmenter::Phase p) {
  switch (p) {
    case StillHandSegmenter::Phase::kWaitingForRest: return "waiting for the hand to rest";
    case StillHandSegmenter::Phase::kAtRest: return "hand at rest, waiting for the grasp";
    case StillHandSegmenter::Phase::kGrasping: return "grasping";
    case StillHandSegmenter::Phase::kDone: return "grasp done";
  }
  return "?";
}

StillHandSegmenter::StillHandSegmenter(const StillHandOptions& o, double rate_hz)
    : opt_(o), rate_hz_(rate_hz) {
  if (!(o.window_s > 0) || !std::isfinite(o.window_s))
    throw Error("still-hand window must be > 0 s");
  if (!(o.radius_m > 0) || !std::isfinite(o.radius_m))
    throw Error("still-hand radius must be > 0 m");
  if (!(o.max_grasp_s > o.window_s) || !std::isfinite(o.max_grasp_s))
    throw Error("longest grasp must be longer than the still-hand window");
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw Error("glove rate must be > 0 Hz");
  window_ = std::max(2, static_cast<int>(std::lround(o.window_s * rate_hz)));
}

bool StillHandSegmenter::stillAt(size_t last) const {
  if (last + 1 < static_cast<size_t>(window_)) return false;
  const size_t first = last + 1 - static_cast<size_t>(window_);
  const auto m = means(frames_, first, last);
  for (size_t t = first; t <= last; ++t)
    if (strayFrom(frames_[t], m) > opt_.radius_m) return false;
  return true;
}

StillHandSegmenter::Phase StillHandSegmenter::add(const link::GloveSample& f) {
  if (phase_ == Phase::kDone) return phase_;
  if (f.sensors_size() != kSensors)
    throw Error("glove frame has " + std::to_string(f.sensors_size()) + " sensors, expected 4");
  frames_.push_back(f);
  const size_t t = frames_.size() - 1;
  switch (phase_) {
    case Phase::kWaitingForRest:
      if (stillAt(t)) phase_ = Phase::kAtRest;
      // Only the last window matters while waiting: drop older frames.
      if (frames_.size() > static_cast<size_t>(window_))
        frames_.erase(frames_.begin(), frames_.end() - window_);
      break;
    case Phase::kAtRest:
      if (!stillAt(t)) {
        // Onset. The resting position is the mean of the last still window; the grasp
        // starts at the last frame near it.
        const auto rest = means(frames_, t - static_cast<size_t>(window_), t - 1);
        size_t s = t;
        while (s > 0 && strayFrom(frames_[s], rest) > opt_.radius_m / 2) --s;
        frames_.erase(frames_.begin(), frames_.begin() + static_cast<std::ptrdiff_t>(s));
        start_ = 0;
        phase_ = Phase::kGrasping;
      } else if (frames_.size() > static_cast<size_t>(window_) + 1) {
        frames_.erase(frames_.begin());  // keep the last still window and one frame
      }
      break;
    case Phase::kGrasping: {
      if (static_cast<double>(frames_.size()) > opt_.max_grasp_s * rate_hz_)
        throw Error("the hand did not come to rest within " + std::to_string(opt_.max_grasp_s) +
                    " s of starting to move (still for " + std::to_string(opt_.window_s) +
                    " s within " + std::to_string(opt_.radius_m) + " m)");
      // Still again, and the window lies after the onset frames.
      if (t >= static_cast<size_t>(2 * window_) && stillAt(t)) {
        const auto rest = means(frames_, t + 1 - static_cast<size_t>(window_), t);
        size_t e = t;
        while (e > start_ && strayFrom(frames_[e], rest) <= opt_.radius_m / 4) --e;
        end_ = std::min(t, e + 1);
        phase_ = Phase::kDone;
      }
      break;
    }
    case Phase::kDone:
      break;
  }
  return phase_;
}

GloveRecording StillHandSegmenter::grasp() const {
  if (phase_ != Phase::kDone) throw Error(std::string("no grasp segmented yet (") + phaseName(phase_) + ")");
  GloveRecording r;
  r.set_rate_hz(rate_hz_);
  for (size_t t = start_; t <= end_; ++t) *r.add_frames() = frames_[t];
  return r;
}

}  // namespace apprentice::grasp
