// The HAL's glove reading as the link's GloveSample (link.proto): the firmware's one
// conversion of a glove sample.
#pragma once
#include "hal/glove.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

inline void toGloveSample(const hal::GloveReading& g, apprentice_link_GloveSample& out) {
  out = apprentice_link_GloveSample_init_zero;
  out.time_us = g.time_us;
  out.sensors_count = hal::kGloveSensors;
  for (int i = 0; i < hal::kGloveSensors; ++i) {
    const hal::SensorPose& p = g.sensor[i];
    out.sensors[i] = {p.position_m[0], p.position_m[1], p.position_m[2], p.quaternion[0],
                      p.quaternion[1], p.quaternion[2], p.quaternion[3]};
  }
}

}  // namespace apprentice::fw
