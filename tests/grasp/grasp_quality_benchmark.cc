// Google Benchmark of one grasp quality call (thesis 4.4.4.1) on n contacts spread over a
// sphere, against building the edge wrenches alone in the same process: the convex hull is
// what costs, and its cost grows steeply with the number of wrenches in 6-D.
#include <cmath>

#include <benchmark/benchmark.h>

#include "host/grasp/grasp_quality.h"

namespace apprentice::grasp {
namespace {

// n contacts on a sphere of radius 4 cm, the first three 120 degrees apart on the equator (the
// reference grasp), further ones above and below it; normals to the centre.
GraspContacts sphereGrasp(int n) {
  GraspContacts g;
  g.torque_radius_m = 0.04;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / 3 + 0.4 * (i / 3);
    const double z = i < 3 ? 0.0 : (i % 2 ? 0.5 : -0.5);
    const Eigen::Vector3d u = Eigen::Vector3d(std::cos(a), std::sin(a), z).normalized();
    g.contacts.push_back({0.04 * u, -u, std::nullopt});
  }
  return g;
}

void BM_EdgeWrenches(benchmark::State& state) {
  const GraspContacts g = sphereGrasp(static_cast<int>(state.range(0)));
  const FrictionCone cone{0.5, static_cast<int>(state.range(1))};
  for (auto _ : state) benchmark::DoNotOptimize(edgeWrenches(g, cone));
}

void BM_GraspQuality(benchmark::State& state) {
  const GraspContacts g = sphereGrasp(static_cast<int>(state.range(0)));
  const FrictionCone cone{0.5, static_cast<int>(state.range(1))};
  for (auto _ : state) benchmark::DoNotOptimize(graspQuality(g, cone));
}

BENCHMARK(BM_EdgeWrenches)->ArgNames({"contacts", "edges"})->Args({3, 8})->Args({4, 8})->Args({5, 8})->Args({3, 16});
BENCHMARK(BM_GraspQuality)->ArgNames({"contacts", "edges"})->Args({3, 8})->Args({4, 8})->Args({5, 8})->Args({3, 16})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace apprentice::grasp

BENCHMARK_MAIN();
