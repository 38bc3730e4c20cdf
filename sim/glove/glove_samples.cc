#include "sim/glove/glove_samples.h"

#include <string>

#include "common/error.h"

namespace apprentice::sim {

link::Pose toProto(const hal::SensorPose& p) {
  link::Pose s;
  s.set_x_m(p.position_m[0]);
  s.set_y_m(p.position_m[1]);
  s.set_z_m(p.position_m[2]);
  s.set_qw(p.quaternion[0]);
  s.set_qx(p.quaternion[1]);
  s.set_qy(p.quaternion[2]);
  s.set_qz(p.quaternion[3]);
  return s;
}

hal::SensorPose fromProto(const link::Pose& s) {
  return hal::SensorPose{{s.x_m(), s.y_m(), s.z_m()}, {s.qw(), s.qx(), s.qy(), s.qz()}};
}

link::GloveSample toProto(const hal::GloveReading& r) {
  link::GloveSample g;
  g.set_time_us(r.time_us);
  for (const hal::SensorPose& p : r.sensor) *g.add_sensors() = toProto(p);
  return g;
}

std::vector<HandKeyframe> keyframesFromRecording(const grasp::GloveRecording& recording) {
  std::vector<HandKeyframe> frames;
  frames.reserve(static_cast<size_t>(recording.frames_size()));
  const uint64_t t0 = recording.frames_size() > 0 ? recording.frames(0).time_us() : 0;
  for (int i = 0; i < recording.frames_size(); ++i) {
    const link::GloveSample& f = recording.frames(i);
    const std::string where = "glove recording: frame " + std::to_string(i);
    if (f.sensors_size() != hal::kGloveSensors)
      throw Error(where + " has " + std::to_string(f.sensors_size()) + " sensors, expected " +
                  std::to_string(hal::kGloveSensors));
    if (f.time_us() < t0) throw Error(where + ": time_us is before the first frame's");
    HandKeyframe k{};
    k.time_s = static_cast<double>(f.time_us() - t0) * 1e-6;
    for (int s = 0; s < hal::kGloveSensors; ++s) k.sensor[s] = fromProto(f.sensors(s));
    frames.push_back(k);
  }
  // KeyframeHandMotion checks increasing times, finiteness and unit quaternions.
  return frames;
}

}  // namespace apprentice::sim
