// The forward pass of the neural grasp mapping (thesis 4.1.2) in fixed-size storage: the glove's
// fingertip positions (9 inputs, or 10 with the object size, 4.1.4) through one hidden layer of
// sigmoid neurons to the robot hand's joint values, at every glove sample. The network is trained
// on the host (host/grasp/neural_grasp_map.h, proto/grasp_map.proto) and handed over as a plain
// GraspMapNetParams. No allocation, no exceptions, float math.
#pragma once
#include <stdint.h>

#include "hal/glove.h"
#include "hal/status.h"

namespace apprentice::fw {

/// A trained network as plain data, the same fields as the host's GraspMapNetwork message.
struct GraspMapNetParams {
  static constexpr int kMaxInputs = 10;
  static constexpr int kMaxHidden = 32;
  static constexpr int kMaxJoints = 16;

  int inputs = 0;  ///< 9, or 10 with the object size
  int hidden = 0;  ///< hidden neurons, 1..kMaxHidden
  int joints = 0;  ///< outputs, 1..kMaxJoints
  float input_min[kMaxInputs] = {};  ///< per input: the value scaled to -1
  float input_max[kMaxInputs] = {};  ///< per input: the value scaled to +1
  float joint_min_rad[kMaxJoints] = {};  ///< per joint: the value of output -1 (and its lower clamp)
  float joint_max_rad[kMaxJoints] = {};  ///< per joint: the value of output +1 (and its upper clamp)
  /// (inputs + 1) x hidden, row-major, the last row the bias; only the first (inputs+1)*hidden used.
  float hidden_weights[(kMaxInputs + 1) * kMaxHidden] = {};
  /// (hidden + 1) x joints, row-major, the last row the bias.
  float output_weights[(kMaxHidden + 1) * kMaxJoints] = {};
  float alpha = 0;  ///< f(s) = beta (1 - exp(-alpha s)) / (1 + exp(-alpha s))
  float beta = 0;
};

/// Eq. 4.1 on the board: the thumb, index and little fingertip sensors relative to the
/// back-of-hand sensor, in its frame (m; p = M (x - x_r), M the back sensor's orientation
/// transposed), into inputs[0..8] in the network's order. kInvalid (inputs untouched) for a
/// non-finite position or a back-of-hand quaternion that is not close to unit length.
hal::Status gloveInputs(const hal::GloveReading& reading, float inputs[9]);

class GraspMapNet {
 public:
  /// Takes a network: kInvalid (and the previous one kept) unless its sizes are in range, its
  /// ranges finite with min < max, its weights finite and alpha, beta > 0.
  hal::Status load(const GraspMapNetParams& params);
  bool loaded() const { return loaded_; }
  int inputs() const { return loaded_ ? params_.inputs : 0; }
  int joints() const { return loaded_ ? params_.joints : 0; }
  /// The joint values (rad, joints() of them, each clamped to its range) for inputs() inputs (m).
  /// kNoData without a network, kInvalid (joints untouched) for a non-finite input.
  hal::Status forward(const float* inputs, float* joints_rad) const;
  /// gloveInputs() and forward() for one glove sample; object_size_m is the 10th input of a
  /// network that takes one (4.1.4) and ignored otherwise.
  hal::Status mapGlove(const hal::GloveReading& reading, float object_size_m, float* joints_rad) const;
  const GraspMapNetParams& params() const { return params_; }

 private:
  GraspMapNetParams params_;
  bool loaded_ = false;
};

}  // namespace apprentice::fw
