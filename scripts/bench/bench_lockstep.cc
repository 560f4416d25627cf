// Lockstep world speed: both arms holding home with JointHoldController (no rendering, no
// recording) against a bare mj_step loop on the same scene over the same simulated time. The
// bare loop holds the arms with constant torques (the gravity torques at home), so both
// simulate the same, nearly still, arms. Argument: physics substeps per 2 ms control period.
// Counter sim_per_wall = simulated seconds per wall second (real-time factor).

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/hold_run.h>

#include <benchmark/benchmark.h>

namespace {

s4c::sim::SceneConfig Scene(int substeps) {
  s4c::sim::SceneConfig scene = s4c::scenarios::LoadScene(s4c::scenarios::ModelPath("scenes/teleop.yaml"));
  scene.timestep = scene.control_period / substeps;
  return scene;
}

// One iteration = one 2 ms control period.
void BM_BareMjStep(benchmark::State& state) {
  s4c::sim::World world(Scene(static_cast<int>(state.range(0))));
  const mjModel* m = world.model();
  mjData* d = world.data();
  mj_forward(m, d);
  for (int i = 0; i < m->nv; ++i) d->qfrc_applied[i] = d->qfrc_bias[i];
  for (auto _ : state)
    for (int s = 0; s < world.substeps(); ++s) mj_step(m, d);
  state.counters["sim_per_wall"] =
      benchmark::Counter(world.control_period() * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareMjStep)->Arg(4)->Arg(2)->Arg(1)->MinTime(2.0);

void BM_LockstepHold(benchmark::State& state) {
  s4c::sim::World world(Scene(static_cast<int>(state.range(0))));
  s4c::scenarios::HoldControllers controllers(world);
  for (auto _ : state) benchmark::DoNotOptimize(controllers.Cycle(nullptr));
  state.counters["sim_per_wall"] =
      benchmark::Counter(world.control_period() * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LockstepHold)->Arg(4)->Arg(2)->Arg(1)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
