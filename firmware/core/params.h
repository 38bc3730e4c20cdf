// Named scalar parameters with defaults and ranges, kept in a DualSlotStore.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "firmware/core/dual_slot_store.h"

namespace apprentice::fw {

/// Every parameter the firmware knows, in storage order. Append only (storage layout).
enum class Param : uint8_t {
  kServoKpScale = 0,     ///< multiplies the joint position gains
  kServoKdScale,         ///< multiplies the joint velocity gains
  kJointVelScale,        ///< default share of the joint velocity limits for moves
  kCartVel_m_s,          ///< default Cartesian speed
  kCartAcc_m_s2,         ///< default Cartesian acceleration
  kWatchdog_ms,          ///< link silence that stops a motion
  kWorkspaceXMin_m, kWorkspaceXMax_m,
  kWorkspaceYMin_m, kWorkspaceYMax_m,
  kWorkspaceZMin_m, kWorkspaceZMax_m,
  kGripForce_n,          ///< default close force
  kTelemetryHz,          ///< default telemetry rate after handshake
  kTeleopFilterAlpha,    ///< gain of the hand tracker that gives the teleop velocity (1 = raw)
  kFixturePerSample,     ///< 1: fixture state estimate at every glove sample; 0: per dead-zone step
  kTeleopFilter,         ///< the hand filter: 0 the alpha-beta tracker, 1 the Kalman filter
  kTeleopHandAccel_m_s2, ///< the Kalman filter's hand acceleration std (process noise)
  kTeleopHandNoise_m,    ///< the glove's noise std for the Kalman filter; 0: estimated on line
  kCount
};

struct ParamInfo {
  const char* name;
  float default_value;
  float min_value;
  float max_value;
};

/// Name, default and range of p.
const ParamInfo& paramInfo(Param p);
/// Looks a parameter up by name; false if unknown.
bool findParam(const char* name, Param& out);

class ParamTable {
 public:
  ParamTable();
  float get(Param p) const { return values_[static_cast<int>(p)]; }
  /// Sets p if value lies in its range (NaN is never in range).
  bool set(Param p, float value);
  /// Loads the newest valid copy from store; keeps defaults when none. A copy saved with
  /// fewer parameters (an older firmware: parameters are appended only) loads those and
  /// leaves the rest at their defaults. Returns true if loaded.
  bool load(DualSlotStore& store);
  /// Writes every value to store.
  hal::Status save(DualSlotStore& store);

 private:
  float values_[static_cast<int>(Param::kCount)];
};

}  // namespace apprentice::fw
