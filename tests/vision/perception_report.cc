// Measures table perception: learns the object set (table_scenes.h) from the scene camera,
// then for each seed renders all objects at a random placement and compares the perceived
// poses with the simulator's ground truth. Prints one line per object placement and the
// summary: detection rate, median and 95th percentile of the position and heading errors.
//
//   perception_report [--placements N] [--first-seed S] [--calibration FILE] [--quiet]
//
// N placements are object placements (each scene places every object once, so a scene
// gives several); seeds S, S+1, ... generate the scenes. Tuning used seeds 1-20 only; the
// held-out figure is seeds 101-200. Without --calibration the camera is taken as the simulator's
// true one; with it, as that calibration (e.g. from apprentice camera calibrate) says.
//
// With PERCEPTION_DEBUG=DIR set, an object not found is searched again accepting any fit, its
// best region and inlier count are printed, and the scene image is written to DIR.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tests/vision/table_scenes.h"

using namespace apprentice;
using namespace apprentice::vision;
using namespace apprentice::vision::table_scenes;

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
  int placements = 100;
  uint64_t first_seed = 101;
  bool quiet = false;
  std::string calibration_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--placements" && i + 1 < argc) placements = std::atoi(argv[++i]);
    else if (a == "--first-seed" && i + 1 < argc) first_seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--quiet") quiet = true;
    else if (a == "--calibration" && i + 1 < argc) calibration_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: perception_report [--placements N] [--first-seed S] [--calibration FILE] [--quiet]\n");
      return 2;
    }
  }
  if (placements < 1) {
    std::fprintf(stderr, "--placements must be at least 1\n");
    return 2;
  }
  try {
    sim::SimWorld world;
    sim::SimCameras cameras;
    renderScene(world, cameras, emptyScene());
    const CalibratedCamera cal = calibration_path.empty() ? calibrationFromSpec(sceneCameraTruth(cameras, world))
                                                          : loadCalibration(calibration_path);
    const auto kinds = objectSet();
    const auto objects = learnObjectSet(cal, kinds);
    for (const auto& o : objects) {
      size_t n = 0;
      for (const auto& v : o.views) n += v.keypoints.size();
      std::printf("learned %-11s %zu view(s), %zu pose-annotated features\n", o.name.c_str(), o.views.size(), n);
    }
    std::vector<double> pos_err_mm, ang_err_deg;
    int tried = 0, found = 0;
    int can_angles = 0;
    for (uint64_t seed = first_seed; tried < placements; ++seed) {
      const auto poses = randomPlacement(kinds, seed);
      const cv::Mat image = renderScene(world, cameras, placementScene(kinds, poses));
      const auto seen = perceiveTableObjects(cal, image, objects);
      const auto truth = world.objectPoses();
      for (size_t i = 0; i < kinds.size() && tried < placements; ++i, ++tried) {
        const auto& t = truth[i].pose();
        const double tx = t.position_m().x(), ty = t.position_m().y(), tt = yawDeg(t);
        const PerceivedObject* p = nullptr;
        for (const auto& s : seen)
          if (s.name == kinds[i].name) p = &s;
        if (!p) {
          if (const char* debug_dir = std::getenv("PERCEPTION_DEBUG")) {
            TablePerceptionOptions dbg;
            dbg.min_inliers = 2;
            const auto d = perceiveTableObjects(cal, image, {objects[i]}, dbg);
            if (!d.empty())
              std::printf("   debug: best %d inliers of %d matches at (%.4f, %.4f, %.1f), vote %.2f region %dx%d+%d+%d\n",
                          d[0].inliers, d[0].matches, d[0].x_m, d[0].y_m, d[0].theta_deg, d[0].score, d[0].region.width,
                          d[0].region.height, d[0].region.x, d[0].region.y);
            cv::imwrite(std::string(debug_dir) + "/seed" + std::to_string(seed) + ".png", image);
          }
          if (!quiet)
            std::printf("seed %3llu %-11s truth (%7.4f, %7.4f, %7.1f)  NOT FOUND\n",
                        static_cast<unsigned long long>(seed), kinds[i].name.c_str(), tx, ty, tt);
          continue;
        }
        ++found;
        const double e = std::hypot(p->x_m - tx, p->y_m - ty) * 1000;
        const double a = angleErrorDeg(p->theta_deg, tt);
        pos_err_mm.push_back(e);
        // The can's heading counts like any other: its wrap's photograph is not symmetric.
        ang_err_deg.push_back(a);
        if (kinds[i].solid.shape == TableObjectSolid::Shape::kCylinder) ++can_angles;
        if (!quiet)
          std::printf("seed %3llu %-11s truth (%7.4f, %7.4f, %7.1f) seen (%7.4f, %7.4f, %7.1f) err %6.1f mm %6.2f deg  "
                      "inliers %3d/%3d rms %.1f mm vote %.2f\n",
                      static_cast<unsigned long long>(seed), kinds[i].name.c_str(), tx, ty, tt, p->x_m, p->y_m,
                      p->theta_deg, e, a, p->inliers, p->matches, p->rms_m * 1000, p->score);
      }
    }
    std::printf("\nplacements %d, found %d (%.1f %%)\n", tried, found, 100.0 * found / tried);
    std::printf("position error: median %.2f mm, p95 %.2f mm, max %.2f mm\n", percentile(pos_err_mm, 0.5),
                percentile(pos_err_mm, 0.95), percentile(pos_err_mm, 1.0));
    std::printf("heading error:  median %.2f deg, p95 %.2f deg, max %.2f deg (%d of them the can's)\n",
                percentile(ang_err_deg, 0.5), percentile(ang_err_deg, 0.95), percentile(ang_err_deg, 1.0), can_angles);
  } catch (const Error& e) {
    std::fprintf(stderr, "perception_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
