// One door run (the default plan, 24 simulated seconds) per controller architecture, without
// rendering (issue 5 target: under 2 s wall), and one 4c-DC run with key frames. Counters give
// the simulated seconds per wall second.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>

#include <benchmark/benchmark.h>

#include <filesystem>

using namespace s4c;
using namespace s4c::scenarios;

namespace {

const DoorStudyConfig& Config() {
  static const DoorStudyConfig c = LoadDoorStudy(ModelPath("scenarios/door.yaml"));
  return c;
}

void BM_DoorRun(benchmark::State& state, const char* controller, bool key_frames) {
  DoorRenderRequest render;
  if (key_frames) render = {(std::filesystem::temp_directory_path() / "s4c_bench_door").string(), false};
  double simulated = 0;
  for (auto _ : state) {
    const DoorLog log = RunDoorTrial(Config(), controller, render);
    simulated += log.end_time();
    benchmark::DoNotOptimize(log.log.rows());
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_DoorRun, 2c-GC, "2c-GC", false)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_DoorRun, 4c-DC, "4c-DC", false)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_DoorRun, 4c-DC_key_frames, "4c-DC", true)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
