// SPDX-License-Identifier: MIT
// Whole solves of two fixed scenes by every registered solver with its default options,
// started from the reference state, without load stepping:
//   two-link-pivot: the two-link pivot chain of bench/micro/micro_scenes.h
//     (data/scenes/two_link_pivot.yaml), N elements per beam;
//   bend45: the 45-degree bend of bench/cases/curved_cantilever_case.cc under the tip force
//     P = 600 (Bathe and Bolourchi), N elements.
// N = 64, 256, 1024, 4096.
//
//   ./build/jointbench_micro --benchmark_filter='Solve/' --benchmark_format=json
//     --benchmark_out=results/solve.json
//
// Solve/<scene>/<solver>/N, wall time per solve in ms, with the counters
//   iterations   solver iterations per solve (Report::iterations)
//   residual     final convergence measure (solvers/measure/convergence.h)
//   converged    fraction of solves with status kConverged (0 or 1: the solves are identical)
//   ms_per_iter  the solver's own wall time (Report::wall_seconds, setup and the final
//                measure included) divided by its iterations
//   cpu_ms_per_iter  the same with Report::cpu_seconds: on a shared machine (load above the
//                core count) wall times inflate and CPU times are the ones to compare
// The solvers come from SolverNames() (solvers/registry.cc), so a newly registered solver is
// benchmarked without editing this file.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/cases/analytic_case.h"
#include "bench/micro/micro_scenes.h"
#include "models/problem.h"
#include "solvers/solver.h"

namespace jb::micro {
namespace {

constexpr int kMeshes[] = {64, 256, 1024, 4096};

// The default tolerance of SolverOptions (1e-10 on the measure, whose rounding floor is ~1e-12
// at these sizes); the time budget of one solve, so that a combination that turns out slow
// stops there (status max_time, converged = 0) instead of stalling the whole run.
constexpr double kMaxSeconds = 60;

const char* const kScenes[] = {"two-link-pivot", "bend45"};

Scene BuildScene(const std::string& scene, int n) {
  if (scene == "bend45") return MakeCase("curved-cantilever-45-600")->BuildScene(n);
  return TwoLinkPivot(n, Kinematics::kMidpoint);
}

// One assembled problem per scene and mesh, shared by every solver (built once).
const Problem& GetProblem(const std::string& scene, int n) {
  static std::map<std::pair<std::string, int>, std::unique_ptr<Problem>> cache;
  auto& p = cache[{scene, n}];
  if (!p) p = std::make_unique<Problem>(BuildScene(scene, n));
  return *p;
}

void BM_Solve(benchmark::State& state, const std::string& scene, const std::string& name) {
  const int n = static_cast<int>(state.range(0));
  const Problem& problem = GetProblem(scene, n);
  const std::unique_ptr<Solver> solver = MakeSolver(name);
  if (!solver) {
    state.SkipWithError(("MakeSolver does not know '" + name + "'").c_str());
    return;
  }
  SolverOptions options;
  options.max_seconds = kMaxSeconds;
  VecX x = problem.x_ref();
  double iterations = 0, residual = 0, converged = 0, wall_seconds = 0, cpu_seconds = 0;
  Report report;
  for (auto _ : state) {
    // Every solve starts from the reference state. The copy (no allocation: same size) is kept
    // out of the timing; pausing costs two clock reads, negligible against a solve.
    state.PauseTiming();
    x = problem.x_ref();
    state.ResumeTiming();
    report = solver->Solve(problem, options, &x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
    if (report.status == SolverStatus::kInvalidInput) {
      state.SkipWithError((name + ": " + report.message).c_str());
      break;
    }
    iterations += report.iterations;
    residual += report.residual;
    converged += report.converged() ? 1 : 0;
    wall_seconds += report.wall_seconds;
    cpu_seconds += report.cpu_seconds;
  }
  using benchmark::Counter;
  state.counters["iterations"] = Counter(iterations, Counter::kAvgIterations);
  state.counters["residual"] = Counter(residual, Counter::kAvgIterations);
  state.counters["converged"] = Counter(converged, Counter::kAvgIterations);
  state.counters["ms_per_iter"] = iterations > 0 ? 1e3 * wall_seconds / iterations : 0;
  state.counters["cpu_ms_per_iter"] = iterations > 0 ? 1e3 * cpu_seconds / iterations : 0;
  if (!report.converged()) state.SetLabel(ToString(report.status));
  state.SetComplexityN(n);
}

bool RegisterSolveBenchmarks() {
  for (const char* scene : kScenes)
    for (const std::string& name : SolverNames()) {
      auto* b = benchmark::RegisterBenchmark(("Solve/" + std::string(scene) + "/" + name).c_str(),
                                             BM_Solve, std::string(scene), name);
      for (int n : kMeshes) b->Arg(n);
      // Small meshes repeat for MinTime; large ones run one solve per repetition. Three
      // repetitions give the medians.
      b->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(0.2)
          ->Repetitions(3)
          ->DisplayAggregatesOnly(true);
    }
  return true;
}

[[maybe_unused]] const bool kRegistered = RegisterSolveBenchmarks();

}  // namespace
}  // namespace jb::micro
