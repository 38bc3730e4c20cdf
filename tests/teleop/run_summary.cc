// Reads a recorded FixtureRun (.pb) and prints what the teleoperation test checks, as one line
// of numbers for a shell script: samples, the tool's first and last position, its largest x, y
// and z over the run, the hand's first and last position (metres, base frame).
//   teleop_run_summary RUN.pb [--samples]   (--samples: then every tool and hand sample)
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>

#include "host/fixture_robot/run_figures.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: teleop_run_summary RUN.pb [--samples]\n");
    return 2;
  }
  try {
    const auto run = apprentice::fixture_robot::loadFixtureRun(argv[1]);
    const auto& a = run.samples(0).tool_m();
    const auto& b = run.samples(run.samples_size() - 1).tool_m();
    double x_max = a.x_m(), y_max = a.y_m(), z_max = a.z_m();
    for (const auto& s : run.samples()) {
      x_max = std::max(x_max, s.tool_m().x_m());
      y_max = std::max(y_max, s.tool_m().y_m());
      z_max = std::max(z_max, s.tool_m().z_m());
    }
    std::printf("samples %d tool_start %.4f %.4f %.4f tool_end %.4f %.4f %.4f tool_max %.4f %.4f %.4f",
                run.samples_size(), a.x_m(), a.y_m(), a.z_m(), b.x_m(), b.y_m(), b.z_m(), x_max, y_max, z_max);
    if (run.hand_size() > 0) {
      const auto& h0 = run.hand(0).hand_m();
      const auto& h1 = run.hand(run.hand_size() - 1).hand_m();
      std::printf(" hand_start %.4f %.4f %.4f hand_end %.4f %.4f %.4f", h0.x_m(), h0.y_m(), h0.z_m(), h1.x_m(),
                  h1.y_m(), h1.z_m());
    }
    std::printf("\n");
    if (argc > 2 && std::strcmp(argv[2], "--samples") == 0)
      for (const auto& s : run.samples())
        std::printf("tool %.3f %.4f %.4f %.4f\n", s.time_s(), s.tool_m().x_m(), s.tool_m().y_m(), s.tool_m().z_m());
    if (argc > 2 && std::strcmp(argv[2], "--samples") == 0)
      for (const auto& h : run.hand())
        std::printf("hand %.3f %.4f %.4f %.4f\n", h.time_s(), h.hand_m().x_m(), h.hand_m().y_m(), h.hand_m().z_m());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop_run_summary: %s\n", e.what());
    return 1;
  }
}
