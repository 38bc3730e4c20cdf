// Where a person took hold of an object and let go of it, in the glove stream of a whole
// demonstration (thesis 5.2: the robot segments the demonstration into the moves of objects).
// A grasp closes the fingers onto the object and a release opens them again: the mean
// distance of the three fingertip sensors from the back-of-hand sensor (the hand's closure)
// drops and rises. The stream is smoothed, and the two levels are found from the recording
// itself (its 10th and 90th percentiles), so hand size and grasp type need no tuning: the
// hand counts as closed below 35 % of the way from the low level to the high one and as open
// again above 65 % (hysteresis against the tracker's noise), and an opening counts as a
// release only if the hand stays open for a while and opens about as high as it closed
// (the objects are moved on one table).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "proto/grasp.pb.h"

namespace apprentice::grasp {

struct HandlingOptions {
  double smoothing_s = 0.2;    ///< centred moving average of the closure
  /// Shorter closures are not handlings: fidgeting, or the relaxed hand dipping under the
  /// threshold at rest (a real hold lasts through the lift, the carry and the lowering).
  double min_hold_s = 1.0;
  /// A hand that opens and closes again within this long still holds the object: the
  /// tracker's slow error lifted the closure over the threshold for a moment, or the fingers
  /// shifted their grip (a real release is followed by the hand's retreat, seconds long).
  double min_open_s = 1.0;
  /// A release puts the object down on the table it was taken from: the hand begins to open
  /// about as high as it closed. A hold (at least min_hold long) that begins to open this much
  /// higher (m, back-of-hand sensor, smoothed; measured where the closure last left the closed
  /// band, since a slowly opening hand has often begun its retreat by the time it counts as
  /// open) is the fingers shifting in the air during the carry, not a release. A closure that
  /// is not a hold (see min_lift_m) holds nothing, so the rule does not join it to the next.
  double max_release_rise_m = 0.04;
  /// A hold carries its object: the hand rises or sinks at least this much while closed (m,
  /// back-of-hand sensor, smoothed). Closures that do not are not handlings: the relaxed hand
  /// at rest curls for a second or so and opens as it lifts off. (Development persons: holds
  /// 8.7 to 19 cm, rest closures at most 4.9 cm.)
  double min_lift_m = 0.06;
  double min_contrast_m = 0.008;  ///< levels closer than this: the hand never closed
  double close_fraction = 0.35, open_fraction = 0.65;
  double grasp_window_s = 1.5; ///< how much of the stream before the closure is the grasp
};

/// One object handled: frame indices and firmware times of the closure and the release.
struct Handling {
  size_t close_index = 0, open_index = 0;
  uint64_t close_us = 0, open_us = 0;
  size_t grasp_start_index = 0;  ///< start of the reach and hand closure (for recognition)
};

/// The mean fingertip distance from the back-of-hand sensor of one frame (m).
double handClosure_m(const link::GloveSample& frame);

/// Every handling in the recording, in time order. Throws Error on a frame without four
/// sensors, on a rate that is not positive, or on options out of range.
std::vector<Handling> segmentHandlings(const GloveRecording& recording, const HandlingOptions& options = {});

/// The frames of the grasp of one handling (its reach and closure), as a recording for a grasp
/// recognizer.
GloveRecording graspOf(const GloveRecording& recording, const Handling& handling);

}  // namespace apprentice::grasp
