// The plot of one fixture run, like thesis fig. 2.8: the end-effector path coloured by the
// most probable state in three projections (with the intended and followed paths), and
// over time the SVM state probabilities (eq. 2.5), the HMM state probabilities (eq. 2.7)
// and the fixturing factor k. OpenCV drawing, written as PNG.
#pragma once
#include <string>

#include <opencv2/core.hpp>

#include "host/fixture_robot/run_figures.h"

namespace apprentice::fixture_robot {

/// What to draw: the run, the model's replay (SVM probabilities; HMM ones too when the run
/// has no firmware estimate) and the state directions for the legend.
struct RunPlotInput {
  const FixtureRun* run = nullptr;
  const FixtureReplay* replay = nullptr;         ///< host SVM (and HMM) estimates per sample
  std::vector<Eigen::Vector3d> directions;       ///< state directions (legend)
  bool hmm_from_firmware = false;                ///< HMM curves and k from the run's samples
  std::string title;
};

/// Draws the figure (1500 x 1100 pixels, BGR). Throws apprentice::Error on missing input.
cv::Mat drawRunPlot(const RunPlotInput& in);

/// drawRunPlot, then writes a PNG atomically; errors name the path.
void writeRunPlot(const std::string& path, const RunPlotInput& in);

}  // namespace apprentice::fixture_robot
