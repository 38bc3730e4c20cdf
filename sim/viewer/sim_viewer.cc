#include "sim/viewer/sim_viewer.h"

#include <unistd.h>

#include <Simbody.h>

#include <climits>
#include <cstdlib>

#include "common/error.h"

namespace apprentice::sim {
namespace {

SimTK::Transform transformOf(const RigidPose& p) {
  SimTK::Mat33 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = p.rotation[r][c];
  return SimTK::Transform(SimTK::Rotation(m, true), SimTK::Vec3(p.position_m[0], p.position_m[1], p.position_m[2]));
}

SimTK::Vec3 vec(const double v[3]) { return SimTK::Vec3(v[0], v[1], v[2]); }

/// Hands the visualizer the latest frame's geometry whenever it draws.
class FrameGenerator final : public SimTK::DecorationGenerator {
 public:
  ViewerFrame frame;
  void generateDecorations(const SimTK::State&, SimTK::Array_<SimTK::DecorativeGeometry>& out) override {
    using namespace SimTK;
    for (const ViewerSolid& s : frame.solids) {
      const VisualPart& p = s.part;
      if (p.shape == VisualPart::Shape::kBox) {
        out.push_back(DecorativeBrick(SimTK::Vec3(p.size_m[0] / 2, p.size_m[1] / 2, p.size_m[2] / 2))
                          .setTransform(transformOf(p.pose))
                          .setColor(vec(s.rgb)));
      } else {  // Simbody's cylinder lies along its y axis; the part's along its z
        SimTK::Transform X = transformOf(p.pose);
        X.updR() = X.R() * Rotation(Pi / 2, XAxis);
        out.push_back(DecorativeCylinder(p.size_m[0] / 2, p.size_m[2] / 2).setTransform(X).setColor(vec(s.rgb)));
      }
    }
    for (const ViewerLine& l : frame.lines)
      out.push_back(DecorativeLine(vec(l.from_m), vec(l.to_m)).setColor(vec(l.rgb)).setLineThickness(l.thickness_px));
    if (!frame.text.empty())
      out.push_back(DecorativeText(frame.text).setIsScreenText(true).setColor(SimTK::Vec3(0, 0, 0)));
  }
};

std::string executableDir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  std::string path(buf, size_t(n));
  return path.substr(0, path.find_last_of('/') + 1);
}

}  // namespace

struct SimViewer::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  std::unique_ptr<SimTK::Visualizer> viz;
  FrameGenerator* frames = nullptr;  // owned by viz
  SimTK::State state;
};

SimViewer::SimViewer(const std::string& title) : impl_(std::make_unique<Impl>()) {
  using namespace SimTK;
  if (!std::getenv("DISPLAY"))
    throw Error("the viewer needs a display: DISPLAY is not set (run under X, or xvfb-run for no screen)");
  impl_->system.setUpDirection(ZAxis);
  impl_->system.realizeTopology();
  impl_->state = impl_->system.getDefaultState();
  try {
    Array_<String> search;
    search.push_back(executableDir());
    impl_->viz = std::make_unique<Visualizer>(impl_->system, search);
  } catch (const std::exception& e) {
    throw Error(std::string("cannot start Simbody's visualizer (Debian's simbody-visualizer, linked as "
                            "simbody-visualizer_d beside the executable): ") + e.what());
  }
  Visualizer& v = *impl_->viz;
  v.setWindowTitle(title);
  v.setMode(Visualizer::Sampling);
  v.setDesiredFrameRate(30);
  v.setBackgroundType(Visualizer::SolidColor);
  v.setBackgroundColor(SimTK::Vec3(0.93, 0.95, 1.0));
  v.setShowSimTime(false);
  v.setShowFrameRate(false);
  v.setCameraFieldOfView(0.9);
  // The camera (which looks along its -z, y up in the image) at the front right of the table,
  // looking at the middle of the robot's side of it.
  const SimTK::Vec3 eye(0.9, -1.3, 1.0), target(-0.35, 0.0, 0.1);
  const UnitVec3 back(eye - target);
  const UnitVec3 right(cross(SimTK::Vec3(0, 0, 1), back));
  const UnitVec3 up(cross(back, right));
  Mat33 axes;
  axes.col(0) = right.asVec3();
  axes.col(1) = up.asVec3();
  axes.col(2) = back.asVec3();
  v.setCameraTransform(Transform(Rotation(axes, true), eye));
  impl_->frames = new FrameGenerator;
  v.addDecorationGenerator(impl_->frames);
}

SimViewer::~SimViewer() = default;

void SimViewer::show(const ViewerFrame& frame) {
  impl_->frames->frame = frame;
  impl_->viz->report(impl_->state);
}

}  // namespace apprentice::sim
