// Lockstep world speed: both arms holding with JointHoldController (no rendering, no
// recording) against a bare mj_step loop on the same scene, covering the same simulated time.
// Counter sim_per_wall = simulated seconds per wall second.

#include "scenarios/config.h"
#include "scenarios/hold_run.h"

#include <benchmark/benchmark.h>

namespace {

using s4c::scenarios::LoadScene;
using s4c::scenarios::ModelPath;

const s4c::sim::SceneConfig& Scene() {
  static const s4c::sim::SceneConfig scene = LoadScene(ModelPath("scenes/teleop.yaml"));
  return scene;
}

// One iteration = one 2 ms control period.
void BM_BareMjStep(benchmark::State& state) {
  s4c::sim::World world(Scene());
  const mjModel* m = world.model();
  mjData* d = world.data();
  for (auto _ : state)
    for (int s = 0; s < world.substeps(); ++s) mj_step(m, d);
  state.counters["sim_per_wall"] =
      benchmark::Counter(world.control_period() * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareMjStep)->MinTime(2.0);

void BM_LockstepHold(benchmark::State& state) {
  s4c::sim::World world(Scene());
  s4c::scenarios::HoldControllers controllers(world);
  for (auto _ : state) benchmark::DoNotOptimize(controllers.Cycle(nullptr));
  state.counters["sim_per_wall"] =
      benchmark::Counter(world.control_period() * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LockstepHold)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
