// The data glove: four 6-DoF magnetic trackers (thesis section 4.1.1).
#pragma once
#include <stdint.h>
#include "hal/status.h"

namespace apprentice::hal {

/// Sensors in the order the thesis names them.
enum class GloveSensor : uint8_t { kBackOfHand = 0, kThumb = 1, kIndex = 2, kLittle = 3 };
constexpr int kGloveSensors = 4;
/// The tracker's sample rate.
constexpr double kGloveRateHz = 30.0;

/// Position (m) and unit quaternion (w, x, y, z) of one sensor in the transmitter frame.
struct SensorPose {
  double position_m[3];
  double quaternion[4];
};

struct GloveReading {
  uint64_t time_us;  ///< firmware time the sample was taken
  SensorPose sensor[kGloveSensors];
};

class Glove {
 public:
  virtual ~Glove() = default;
  /// The newest sample if one arrived since the last call; Status::kNoData otherwise.
  virtual Status read(GloveReading& out) = 0;
};

}  // namespace apprentice::hal
