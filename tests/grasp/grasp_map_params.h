// The host's trained grasp map network (proto/grasp_map.proto) as the firmware's plain struct
// (firmware/core/grasp_map_net.h), for the tests that run the firmware's forward pass.
#pragma once
#include "firmware/core/grasp_map_net.h"
#include "proto/grasp_map.pb.h"

namespace apprentice::test {

inline fw::GraspMapNetParams firmwareParams(const grasp::GraspMapNetwork& m) {
  fw::GraspMapNetParams p;
  p.inputs = m.inputs_size();
  p.hidden = static_cast<int>(m.hidden());
  p.joints = m.joints_size();
  for (int i = 0; i < p.inputs; ++i) {
    p.input_min[i] = static_cast<float>(m.input_min(i));
    p.input_max[i] = static_cast<float>(m.input_max(i));
  }
  for (int j = 0; j < p.joints; ++j) {
    p.joint_min_rad[j] = static_cast<float>(m.joint_min_rad(j));
    p.joint_max_rad[j] = static_cast<float>(m.joint_max_rad(j));
  }
  for (int k = 0; k < m.hidden_weights_size(); ++k) p.hidden_weights[k] = static_cast<float>(m.hidden_weights(k));
  for (int k = 0; k < m.output_weights_size(); ++k) p.output_weights[k] = static_cast<float>(m.output_weights(k));
  p.alpha = static_cast<float>(m.alpha());
  p.beta = static_cast<float>(m.beta());
  return p;
}

}  // namespace apprentice::test
