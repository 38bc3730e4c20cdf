// The board's frame stream: frames of one camera grabbed at fixed instants of firmware time
// and queued until the host takes them, as a camera with a hardware trigger and a frame
// buffer would deliver them. A recording then gets the same frames however fast or slow the
// host is; only a host that leaves the queue full loses frames, and they are counted.
#pragma once
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "proto/sim.pb.h"

namespace apprentice::sim {

class FrameStreamQueue {
 public:
  static constexpr uint32_t kDefaultQueue = 64;
  static constexpr uint32_t kMaxQueue = 256;

  /// Starts (interval > 0) or stops (interval 0) the stream at firmware time now_us; a start
  /// restarts the counts and drops frames still queued from an earlier stream, a stop keeps
  /// them for the host to take. `cameras` are the names the board has. Throws
  /// apprentice::Error, changing nothing, for an unknown camera, an interval that is negative,
  /// not finite, under 1 ms or over 60 s, or a queue size over kMaxQueue.
  void configure(const sim::FrameStream& request, const std::vector<std::string>& cameras, uint64_t now_us);
  /// Whether a frame is due at firmware time now_us (then grab it and call add()).
  bool due(uint64_t now_us) const { return active_ && now_us >= next_us_; }
  const std::string& camera() const { return camera_; }
  /// Queues the frame grabbed for the instant that was due (dropped and counted when the queue
  /// is full) and schedules the next instant on the same grid: start + k x interval.
  void add(CameraFrame frame);
  /// Moves up to `max_frames` (0: all) queued frames, oldest first, into `out`, as long as
  /// their data stays under `max_bytes` in total (at least one frame is taken when any is
  /// queued).
  void take(uint32_t max_frames, size_t max_bytes, google::protobuf::RepeatedPtrField<CameraFrame>& out);
  FrameStreamStatus status() const;
  /// Stops grabbing (as configure() with interval 0); queued frames stay to be taken.
  void stop() { active_ = false; }

 private:
  bool active_ = false;
  std::string camera_;
  uint64_t interval_us_ = 0;
  uint64_t start_us_ = 0;
  uint64_t next_us_ = 0;
  uint32_t max_queued_ = kDefaultQueue;
  uint32_t grabbed_ = 0;
  uint32_t dropped_ = 0;
  std::deque<CameraFrame> queue_;
};

}  // namespace apprentice::sim
