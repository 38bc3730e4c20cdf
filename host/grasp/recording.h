// Glove recordings (proto GloveRecording, frames of link.proto's GloveSample): validation of
// files from outside, reading a folder of them, and cutting the first part of a grasp for
// intention recognition (4.3.6.4).
#pragma once
#include <string>
#include <vector>

#include "proto/grasp.pb.h"

namespace apprentice::grasp {

/// The glove's sensors per sample: back of hand, thumb, index, little fingertip.
constexpr int kGloveSensors = 4;
/// Fewest frames a grasp recording may have (the HMMs have 5 states; a third of a second).
constexpr int kMinRecordingFrames = 10;
/// Fewest frames a partial grasp (a fraction of a recording) is cut to.
constexpr int kMinPartialFrames = 2;

/// Throws Error, prefixed by `where`, unless the recording has at least min_frames frames,
/// each of exactly four sensors with finite positions and unit quaternions (norm within
/// 1 +- 0.05), strictly increasing time stamps, a positive rate, and either no grasp label
/// or a known one (require_label demands one).
void validateRecording(const GloveRecording& rec, const std::string& where,
                       bool require_label = false, int min_frames = kMinRecordingFrames);

/// Reads and validates one binary recording file.
GloveRecording readRecording(const std::string& path, bool require_label = false);

/// Every *.pb under dir (one level of grasp folders, as `glove synth` writes them, or flat),
/// sorted by path, validated and labelled; a recording whose label disagrees with its folder
/// name is rejected. Throws Error if dir holds none.
std::vector<GloveRecording> readRecordingFolder(const std::string& dir);

/// The frames taken in the first `fraction` (0, 1] of the recording's duration, by their time
/// stamps (sampleClock()), at least kMinPartialFrames.
GloveRecording firstFraction(const GloveRecording& rec, double fraction);

}  // namespace apprentice::grasp
