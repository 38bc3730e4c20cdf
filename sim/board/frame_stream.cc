#include "sim/board/frame_stream.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace apprentice::sim {

void FrameStreamQueue::configure(const sim::FrameStream& r, const std::vector<std::string>& cameras, uint64_t now_us) {
  const double interval = r.interval_s();
  if (!std::isfinite(interval) || interval < 0 || (interval > 0 && interval < 1e-3) || interval > 60.0)
    throw Error("stream_frames: interval_s must be 0 (stop) or in [0.001, 60] s");
  if (r.max_queued() > kMaxQueue)
    throw Error("stream_frames: max_queued must be at most " + std::to_string(kMaxQueue));
  if (interval == 0) {
    stop();
    return;
  }
  if (std::find(cameras.begin(), cameras.end(), r.camera()) == cameras.end())
    throw Error("stream_frames: no camera named \"" + r.camera() + "\" on this board");
  *this = FrameStreamQueue();
  active_ = true;
  camera_ = r.camera();
  interval_us_ = static_cast<uint64_t>(std::llround(interval * 1e6));
  start_us_ = next_us_ = now_us;
  max_queued_ = r.max_queued() == 0 ? kDefaultQueue : r.max_queued();
}

void FrameStreamQueue::add(CameraFrame frame) {
  const uint64_t now = std::max(next_us_, static_cast<uint64_t>(frame.time_us()));
  ++grabbed_;
  if (queue_.size() < max_queued_) queue_.push_back(std::move(frame));
  else ++dropped_;
  // The next instant of the grid after now: a board that fell behind skips instants rather
  // than bunching frames.
  next_us_ = start_us_ + ((now - start_us_) / interval_us_ + 1) * interval_us_;
}

void FrameStreamQueue::take(uint32_t max_frames, size_t max_bytes, google::protobuf::RepeatedPtrField<CameraFrame>& out) {
  size_t bytes = 0;
  while (!queue_.empty() && (max_frames == 0 || static_cast<uint32_t>(out.size()) < max_frames)) {
    const size_t size = queue_.front().data().size();
    if (out.size() > 0 && bytes + size > max_bytes) break;
    bytes += size;
    *out.Add() = std::move(queue_.front());
    queue_.pop_front();
  }
}

FrameStreamStatus FrameStreamQueue::status() const {
  FrameStreamStatus s;
  s.set_active(active_);
  s.set_camera(camera_);
  s.set_interval_s(static_cast<double>(interval_us_) * 1e-6);
  s.set_queued(static_cast<uint32_t>(queue_.size()));
  s.set_grabbed(grabbed_);
  s.set_dropped(dropped_);
  if (active_) s.set_next_us(next_us_);
  return s;
}

}  // namespace apprentice::sim
