// What the firmware's parts answer to a command: the CommandAck's result and detail, and the
// faults they report while running.
#pragma once
#include "proto/link.npb.h"

namespace apprentice::fw {

/// The answer to one command (CommandAck.result and .detail; detail is a string literal).
struct CommandResult {
  apprentice_link_Result result;
  const char* detail;
};

inline CommandResult accepted(const char* detail = "") {
  return {apprentice_link_Result_RESULT_OK, detail};
}
inline CommandResult refused(apprentice_link_Result result, const char* detail) {
  return {result, detail};
}

/// Where a part of the firmware reports a fault: the firmware latches it, tells the host once
/// (a Fault message) and stops the motion.
class FaultReporter {
 public:
  virtual void raise(apprentice_link_FaultCode code, int joint, double value, const char* detail) = 0;

 protected:
  ~FaultReporter() = default;
};

}  // namespace apprentice::fw
