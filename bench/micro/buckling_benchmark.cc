// SPDX-License-Identifier: MIT
// `critical` (solvers/analyses/buckling.h) on data/scenes/euler_column.yaml at N = 64 ... 4096, the
// sparse LDL^T and inverse iteration path, newton-rtr for the first equilibrium:
//
//   ./build/jointbench_micro --benchmark_filter=Critical
//
// Counters: equilibria (load points evaluated), relative_error (lambda_cr against the model's
// exact pi^2 EI / (4 L^2)).
#include <benchmark/benchmark.h>

#include <cmath>

#include "models/scene/scene_reader.h"
#include "solvers/analyses/buckling.h"

namespace jb::micro {
namespace {

void Critical(benchmark::State& state) {
  const Scene scene = ReadSceneFile(JB_SOURCE_DIR "/data/scenes/euler_column.yaml");
  BucklingOptions bo;
  bo.elements_override = static_cast<int>(state.range(0));
  const auto solver = MakeSolver("newton-rtr");
  BucklingResult r;
  for (auto _ : state) r = FindCriticalLoad(scene, *solver, {}, bo);
  state.counters["equilibria"] = r.evaluations;
  state.counters["relative_error"] = std::abs(r.lambda_cr - M_PI * M_PI / 4) / (M_PI * M_PI / 4);
  state.SetComplexityN(state.range(0));
}

BENCHMARK(Critical)
    ->RangeMultiplier(4)
    ->Range(64, 4096)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

}  // namespace
}  // namespace jb::micro
