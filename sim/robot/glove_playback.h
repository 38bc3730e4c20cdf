// Glove recordings (proto/grasp.proto) played on the simulated glove: the sim endpoint's
// play_glove request, so a recorded or emulated grasp reaches the firmware's glove stream.
#pragma once
#include <vector>

#include "proto/grasp.pb.h"
#include "sim/robot/sim_hal.h"

namespace apprentice::sim {

/// The recording's frames as keyframes, times relative to the first frame. Throws
/// apprentice::Error naming the frame when a frame has other than four sensors, its times do
/// not increase, or a pose is not finite or its quaternion not of unit norm.
std::vector<HandKeyframe> keyframesFromRecording(const grasp::GloveRecording& recording);

}  // namespace apprentice::sim
