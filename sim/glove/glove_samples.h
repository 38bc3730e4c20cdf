// The simulated glove's samples in the schema's one shape (link.proto Pose and
// GloveSample): the conversions between the HAL's glove types and it, and glove recordings
// (proto/grasp.proto) as a hand motion the simulated glove can play.
#pragma once
#include <vector>

#include "hal/glove.h"
#include "proto/grasp.pb.h"
#include "proto/link.pb.h"
#include "sim/glove/hand_motion.h"

namespace apprentice::sim {

/// A HAL sensor pose in the schema's shape, and back.
link::Pose toProto(const hal::SensorPose& pose);
hal::SensorPose fromProto(const link::Pose& pose);
/// A HAL glove reading (four sensors) as a glove sample.
link::GloveSample toProto(const hal::GloveReading& reading);

/// The recording's frames as keyframes, times relative to the first frame. Throws
/// apprentice::Error naming the frame when a frame has other than four sensors, its times do
/// not increase, or a pose is not finite or its quaternion not of unit norm.
std::vector<HandKeyframe> keyframesFromRecording(const grasp::GloveRecording& recording);

}  // namespace apprentice::sim
