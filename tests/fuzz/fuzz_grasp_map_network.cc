// Fuzz target: a grasp mapping network (`grasp map eval --model`, from `grasp map train`): the
// protobuf file, host/grasp's validation of what it holds, and, when it passes, the network run
// on inputs across its range (a model that passes must never make the forward pass fail).
#include <Eigen/Dense>

#include "host/grasp/neural_grasp_map.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) {
  const apprentice::grasp::GraspMapNetwork m = apprentice::grasp::loadGraspMapNetwork(path, "");
  for (double s : {-0.5, 0.0, 0.5, 1.0, 1.5}) {
    Eigen::VectorXd x(m.inputs_size());
    for (int i = 0; i < x.size(); ++i) x(i) = m.input_min(i) + s * (m.input_max(i) - m.input_min(i));
    const Eigen::VectorXd q = apprentice::grasp::predictGraspMap(m, x);
    for (int j = 0; j < q.size(); ++j)
      if (!(q(j) >= m.joint_min_rad(j) && q(j) <= m.joint_max_rad(j))) __builtin_trap();
  }
}
APPRENTICE_FILE_FUZZ_TARGET(".pb", load)
