#include "sim/robot/glove_playback.h"

#include <string>

#include "common/error.h"

namespace apprentice::sim {

std::vector<HandKeyframe> keyframesFromRecording(const grasp::GloveRecording& recording) {
  std::vector<HandKeyframe> frames;
  frames.reserve(static_cast<size_t>(recording.frames_size()));
  const uint64_t t0 = recording.frames_size() > 0 ? recording.frames(0).time_us() : 0;
  for (int i = 0; i < recording.frames_size(); ++i) {
    const grasp::GloveFrame& f = recording.frames(i);
    const std::string where = "glove recording: frame " + std::to_string(i);
    if (f.sensors_size() != hal::kGloveSensors)
      throw Error(where + " has " + std::to_string(f.sensors_size()) + " sensors, expected " +
                  std::to_string(hal::kGloveSensors));
    if (f.time_us() < t0) throw Error(where + ": time_us is before the first frame's");
    HandKeyframe k{};
    k.time_s = static_cast<double>(f.time_us() - t0) * 1e-6;
    for (int s = 0; s < hal::kGloveSensors; ++s) {
      const grasp::SensorPose& p = f.sensors(s);
      k.sensor[s].position_m[0] = p.x_m();
      k.sensor[s].position_m[1] = p.y_m();
      k.sensor[s].position_m[2] = p.z_m();
      k.sensor[s].quaternion[0] = p.qw();
      k.sensor[s].quaternion[1] = p.qx();
      k.sensor[s].quaternion[2] = p.qy();
      k.sensor[s].quaternion[3] = p.qz();
    }
    frames.push_back(k);
  }
  // KeyframeHandMotion checks increasing times, finiteness and unit quaternions.
  return frames;
}

}  // namespace apprentice::sim
