// The live simulation in Simbody's own visualizer (Debian's simbody-visualizer, a separate
// process drawing with OpenGL): whatever the board hands it each frame, as solids, lines and a
// line of screen text, in the robot base frame (z up). The viewer has its own empty Simbody
// system as its canvas, so it outlives scene loads and needs nothing of the world's model.
// Simbody stays behind this header (pimpl).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "sim/robot/sim_world.h"

namespace apprentice::sim {

struct ViewerSolid {
  VisualPart part;
  double rgb[3] = {0.6, 0.6, 0.6};  ///< 0..1
};

struct ViewerLine {
  double from_m[3], to_m[3];
  double rgb[3] = {0.1, 0.3, 0.9};
  double thickness_px = 2;
};

struct ViewerFrame {
  std::vector<ViewerSolid> solids;
  std::vector<ViewerLine> lines;
  std::string text;  ///< shown at the top of the window
};

class SimViewer {
 public:
  /// Starts the visualizer process with a window named `title`, looking at the table from the
  /// front right. The helper is looked for beside the running executable first (named
  /// simbody-visualizer_d: Debian's Simbody is built without NDEBUG), then where Simbody
  /// looks. Throws apprentice::Error, with what to do, when it cannot start (no helper, no
  /// display).
  explicit SimViewer(const std::string& title);
  ~SimViewer();
  SimViewer(const SimViewer&) = delete;
  SimViewer& operator=(const SimViewer&) = delete;
  /// Draws one frame (the visualizer keeps up to 30 a second and drops the rest).
  void show(const ViewerFrame& frame);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apprentice::sim
