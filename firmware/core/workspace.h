// The workspace box the tool must stay in (parameters ws.*), as motions and safety check it.
#pragma once
#include <Eigen/Core>

#include "firmware/core/params.h"

namespace apprentice::fw {

/// True when p (m, base frame) lies inside the workspace widened by margin_m on every side.
inline bool insideWorkspace(const ParamTable& params, const Eigen::Vector3d& p, double margin_m) {
  return p.x() >= params.get(Param::kWorkspaceXMin_m) - margin_m &&
         p.x() <= params.get(Param::kWorkspaceXMax_m) + margin_m &&
         p.y() >= params.get(Param::kWorkspaceYMin_m) - margin_m &&
         p.y() <= params.get(Param::kWorkspaceYMax_m) + margin_m &&
         p.z() >= params.get(Param::kWorkspaceZMin_m) - margin_m &&
         p.z() <= params.get(Param::kWorkspaceZMax_m) + margin_m;
}

}  // namespace apprentice::fw
