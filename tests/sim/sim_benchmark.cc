// Real-time factor of the simulator (sim seconds per wall second) at a 1 kHz control period
// with the arm, the gripper and three objects in contact: a box squeezed between the jaws
// while it stands on the table, a second box and a cylinder standing beside it. A joint PD
// with Simbody's gravity compensation holds the arm, as the firmware's servo would.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "sim/robot/sim_world.h"
#include "tests/sim/test_objects.h"
#include "tests/sim/test_postures.h"

namespace apprentice::sim {
namespace {

SceneObject object(const std::string& name, SceneObject::Shape shape, double x, double y,
                   double sx, double sz, double mass) {
  return testing::restingObject(name, shape, x, y, sx, shape == SceneObject::SHAPE_BOX ? sx : 0, sz, mass);
}

void holdStep(SimWorld& w, const double q_ref[6], double grip_n) {
  const double kp[6] = {600, 600, 400, 60, 60, 20}, kd[6] = {40, 40, 25, 3, 3, 1};
  double q[6], u[6], g[6], tau[6];
  w.jointPositions(q);
  w.jointVelocities(u);
  w.gravityTorques(q, g);
  for (int i = 0; i < 6; ++i) tau[i] = kp[i] * (q_ref[i] - q[i]) - kd[i] * u[i] + g[i];
  w.setJointTorques(tau);
  w.setGripperForce(grip_n);
  w.step();
}

void BM_RealTimeFactorGraspAndThreeObjects(benchmark::State& state) {
  SimWorld w;
  double q[6];
  posture::solveXZ(w, -0.45, 0.045, q);  // TCP 1 cm above the held box's centre
  const RigidPose tcp = w.toolPoseAt(q);
  Scene s = defaultScene();
  for (double v : q) s.add_initial_joints_rad(v);
  *s.add_objects() = object("held", SceneObject::SHAPE_BOX, tcp.position_m[0],
                            tcp.position_m[1], 0.05, 0.07, 0.2);
  *s.add_objects() = object("box2", SceneObject::SHAPE_BOX, -0.55, 0.1, 0.06, 0.06, 0.3);
  *s.add_objects() = object("can", SceneObject::SHAPE_CYLINDER, -0.35, 0.1, 0.066, 0.12, 0.35);
  w.loadScene(s);
  for (int k = 0; k < 500; ++k) holdStep(w, q, -40);  // close on the box and settle
  if (std::abs(w.gripperSqueezeForce_n() - 40) > 5)
    state.SkipWithError("the gripper is not squeezing the box");
  const uint64_t t0_us = w.time_us(), steps0 = w.integratorSteps();
  const auto wall0 = std::chrono::steady_clock::now();
  for (auto _ : state) holdStep(w, q, -40);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double sim_s = (w.time_us() - t0_us) * 1e-6;
  // Per CPU second (what one core delivers) and per wall second (what this busy machine did).
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = sim_s / wall_s;
  state.counters["integrator_steps_per_period"] =
      static_cast<double>(w.integratorSteps() - steps0) / static_cast<double>(state.iterations());
  state.counters["squeeze_N"] = w.gripperSqueezeForce_n();
}
BENCHMARK(BM_RealTimeFactorGraspAndThreeObjects)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

// The same world with the arm alone (no objects), for reference.
void BM_RealTimeFactorArmOnly(benchmark::State& state) {
  SimWorld w;
  double q[6];
  posture::solveXZ(w, -0.45, 0.2, q);
  Scene s = defaultScene();
  for (double v : q) s.add_initial_joints_rad(v);
  w.loadScene(s);
  const uint64_t t0_us = w.time_us();
  const auto wall0 = std::chrono::steady_clock::now();
  for (auto _ : state) holdStep(w, q, 0);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double sim_s = (w.time_us() - t0_us) * 1e-6;
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = sim_s / wall_s;
}
BENCHMARK(BM_RealTimeFactorArmOnly)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace
}  // namespace apprentice::sim

BENCHMARK_MAIN();
