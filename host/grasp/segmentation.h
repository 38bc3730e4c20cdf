// Where a grasp starts and ends in a continuous glove stream (for `grasp recognize --link`).
// The thesis assumes both are known (4.3.3); on-line, the person rests the hand before the
// grasp and the hand comes to rest on the object at its end. The segmenter finds that:
//
//   waiting for rest --(the hand still for a window)--> at rest
//   at rest --(a sensor leaves the still radius)--> grasping
//   grasping --(the hand still again for a window)--> done
//
// "Still" for a window of W frames: every sensor's position stays within radius_m of its mean
// over the window. The grasp starts at the last frame before the onset at which every sensor
// was within radius_m / 2 of its resting position, and ends at the last frame that is more
// than radius_m / 4 from the final resting position, so the slow start of the reach and the
// last of the hand closure are kept.
#pragma once
#include <string>
#include <vector>

#include "proto/grasp.pb.h"

namespace apprentice::grasp {

struct StillHandOptions {
  double window_s = 0.3;   ///< how long the hand must be still to count as resting
  double radius_m = 0.02;  ///< how far (m) any sensor may stray from its mean while still
  double max_grasp_s = 10; ///< a grasp longer than this is an error (the hand never rested)
};

class StillHandSegmenter {
 public:
  enum class Phase { kWaitingForRest, kAtRest, kGrasping, kDone };

  /// Throws Error unless window_s > 0, radius_m > 0, max_grasp_s > window_s and rate_hz > 0.
  explicit StillHandSegmenter(const StillHandOptions& options = {}, double rate_hz = 30.0);

  /// Adds the next frame of the stream (exactly four sensors); returns the phase after it.
  /// Frames after kDone are ignored. Throws Error on a frame without four sensors, or when
  /// a grasp goes on for more than max_grasp_s.
  Phase add(const link::GloveSample& frame);
  Phase phase() const { return phase_; }
  /// The segmented grasp (kDone only; throws Error before): frames as received, times
  /// unchanged, rate as given, no label.
  GloveRecording grasp() const;
  /// Frames per still window.
  int windowFrames() const { return window_; }

 private:
  bool stillAt(size_t last) const;
  StillHandOptions opt_;
  double rate_hz_;
  int window_;
  Phase phase_ = Phase::kWaitingForRest;
  std::vector<link::GloveSample> frames_;  // kept from the rest window before the grasp on
  size_t start_ = 0, end_ = 0;      // the grasp's first and last frame in frames_
};

const char* phaseName(StillHandSegmenter::Phase p);

}  // namespace apprentice::grasp
