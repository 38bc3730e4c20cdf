#include "firmware/core/params.h"

#include <string.h>

namespace apprentice::fw {

namespace {
const ParamInfo kInfo[] = {
    {"servo.kp_scale", 1.0f, 0.1f, 3.0f},
    {"servo.kd_scale", 1.0f, 0.1f, 3.0f},
    {"joint.vel_scale", 0.5f, 0.01f, 1.0f},
    {"cart.vel_m_s", 0.25f, 0.01f, 1.0f},
    {"cart.acc_m_s2", 0.5f, 0.05f, 3.0f},
    {"watchdog_ms", 250.0f, 20.0f, 5000.0f},
    {"ws.x_min_m", -0.95f, -1.2f, 1.2f},
    {"ws.x_max_m", 0.95f, -1.2f, 1.2f},
    {"ws.y_min_m", -0.95f, -1.2f, 1.2f},
    {"ws.y_max_m", 0.95f, -1.2f, 1.2f},
    {"ws.z_min_m", 0.005f, -0.5f, 1.2f},
    {"ws.z_max_m", 1.0f, -0.5f, 1.5f},
    {"grip.force_n", 40.0f, 5.0f, 100.0f},
    {"telemetry_hz", 100.0f, 0.0f, 1000.0f},
    {"teleop.filter_alpha", 0.5f, 0.05f, 1.0f},
    {"fixture.per_sample", 1.0f, 0.0f, 1.0f},
    {"teleop.filter", 1.0f, 0.0f, 1.0f},
    {"teleop.hand_accel_m_s2", 1.0f, 0.05f, 20.0f},
    {"teleop.hand_noise_m", 0.0f, 0.0f, 0.05f},
};
static_assert(sizeof(kInfo) / sizeof(kInfo[0]) == static_cast<size_t>(Param::kCount),
              "one ParamInfo per Param");
}  // namespace

const ParamInfo& paramInfo(Param p) { return kInfo[static_cast<int>(p)]; }

bool findParam(const char* name, Param& out) {
  for (int i = 0; i < static_cast<int>(Param::kCount); ++i) {
    if (strcmp(kInfo[i].name, name) == 0) {
      out = static_cast<Param>(i);
      return true;
    }
  }
  return false;
}

ParamTable::ParamTable() {
  for (int i = 0; i < static_cast<int>(Param::kCount); ++i) values_[i] = kInfo[i].default_value;
}

bool ParamTable::set(Param p, float v) {
  const ParamInfo& info = paramInfo(p);
  if (!(v >= info.min_value && v <= info.max_value)) return false;
  values_[static_cast<int>(p)] = v;
  return true;
}

bool ParamTable::load(DualSlotStore& store) {
  const long len = store.find();
  // Parameters are only ever appended, so a copy saved by an older firmware is a prefix of
  // today's table: its values load and the newer parameters keep their defaults.
  if (len <= 0 || len > static_cast<long>(sizeof(values_)) || len % static_cast<long>(sizeof(float)) != 0)
    return false;
  const int stored = static_cast<int>(len / static_cast<long>(sizeof(float)));
  float v[static_cast<int>(Param::kCount)];
  if (store.read(0, reinterpret_cast<uint8_t*>(v), static_cast<size_t>(len)) != hal::Status::kOk) return false;
  // A stored value outside today's range falls back to its default.
  for (int i = 0; i < static_cast<int>(Param::kCount); ++i)
    if (i >= stored || !set(static_cast<Param>(i), v[i])) values_[i] = kInfo[i].default_value;
  return true;
}

hal::Status ParamTable::save(DualSlotStore& store) {
  return store.write(reinterpret_cast<const uint8_t*>(values_), sizeof(values_));
}

}  // namespace apprentice::fw
