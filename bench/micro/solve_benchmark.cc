// SPDX-License-Identifier: MIT
// Whole solves of one fixed case by every registered solver (DESIGN.md §3 and §6, STYLE rule
// 11): the two-link pivot chain of bench/micro/micro_scenes.h at N = 16 ... 4096 elements per
// beam, started from the reference state.
//
//   ./build/jointbench_micro --benchmark_format=json --benchmark_out=results/micro.json
//     --benchmark_filter=Solve/ceres-energy
//
// Solve/<solver>/N, wall time per solve in ms, with the counters
//   iterations   solver iterations per solve (Report::iterations)
//   residual     final EquilibriumResidual (solvers/residual.h), dimensionless
//   converged    fraction of solves with status kConverged (0 or 1: the solves are identical)
//   ms_per_iter  the solver's own wall time (Report::wall_seconds, setup included) divided by
//                its iterations
//   cpu_ms_per_iter  the same with Report::cpu_seconds: on a shared machine (load above the
//                core count) wall times inflate and CPU times are the ones to compare
// The solvers come from SolverNames() (solvers/registry.cc), so a newly registered solver is
// benchmarked without editing this file; kSkipped below lists what is left out and why.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/micro/micro_scenes.h"
#include "models/problem.h"
#include "solvers/solver.h"

namespace jb::micro {
namespace {

constexpr int kMeshes[] = {16, 64, 256, 1024, 4096};

// Tolerance on the dimensionless equilibrium residual. The residual has a round-off floor that
// grows like EA eps / (h F_s) (a nodal force imbalance is a difference of element forces
// EA (v_3 - 1), with v_3 = |r_{n+1} - r_n| / h): measured with ceres-energy on this case,
// 3.5e-11, 2.0e-10, 1.1e-9, 4.5e-9, 1.9e-8 at N = 16, 64, 256, 1024, 4096. 1e-8 is the tightest
// round tolerance above that floor up to N = 1024, so those solves time convergence to one
// fixed, tight accuracy and not a stall on round-off. At N = 4096 the floor lies above it: that
// row reports converged = 0 and the iterations spent on the plateau (ceres-energy reaches 2e-8
// at iteration 38, then stalls until Ceres stops); it is kept on purpose, to show the floor.
constexpr double kTolerance = 1e-8;
// The time budget of one solve (SolverOptions::max_seconds): a combination that is not in
// kSkipped but turns out slower stops there (status max_time, converged = 0) instead of stalling
// the whole run.
constexpr double kMaxSeconds = 20;

// Combinations left out because one solve takes well over the budget: gradient-flow-l2, whose
// step count grows like N^2 (22,720 steps at 4 elements per beam; tests/solvers/
// gradient_flow_test.cc measures the exponent), from N = 64 on. The flows get 200,000 steps
// (the shared default of 2,000 is a Ceres-sized cap). Re-measured 2026-12-13 after the
// ceres-equilibrium Newton iteration and the Barzilai-Borwein flows landed.
struct Skip {
  const char* solver;
  int min_elements;  // skipped for N >= min_elements
};
constexpr Skip kSkipped[] = {{"gradient-flow-l2", 64}};

bool IsSkipped(const std::string& solver, int n) {
  for (const Skip& s : kSkipped)
    if (solver == s.solver && n >= s.min_elements) return true;
  return false;
}

// One assembled problem per mesh, shared by every solver (STYLE rule 11: built once).
const Problem& GetProblem(int elements_per_beam) {
  static std::map<int, std::unique_ptr<Problem>> cache;
  auto& p = cache[elements_per_beam];
  if (!p) p = std::make_unique<Problem>(TwoLinkPivot(elements_per_beam, Kinematics::kMidpoint));
  return *p;
}

void BM_Solve(benchmark::State& state, const std::string& name) {
  const int n = static_cast<int>(state.range(0));
  const Problem& problem = GetProblem(n);
  const std::unique_ptr<Solver> solver = MakeSolver(name);
  if (!solver) {
    state.SkipWithError(("MakeSolver does not know '" + name + "'").c_str());
    return;
  }
  SolverOptions options;
  options.tolerance = kTolerance;
  options.max_seconds = kMaxSeconds;
  if (name.rfind("gradient-flow", 0) == 0) options.max_iterations = 200000;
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
  for (const std::string& name : SolverNames()) {
    std::vector<int> meshes;
    for (int n : kMeshes)
      if (!IsSkipped(name, n)) meshes.push_back(n);
    if (meshes.empty()) continue;
    auto* b = benchmark::RegisterBenchmark(("Solve/" + name).c_str(), BM_Solve, name);
    for (int n : meshes) b->Arg(n);
    // Small meshes repeat for MinTime; large ones run one solve per repetition. Three
    // repetitions give the medians (STYLE rule 11).
    b->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MinTime(0.2)
        ->Repetitions(3)
        ->DisplayAggregatesOnly(true);
    // Fit of the time per solve in N (the best of o1, oN, oNlogN, oN^2, ...) for the Ceres
    // solvers. The sparse factorisation of the banded system makes one iteration about linear
    // in N; the fit of a whole solve also carries the iteration count (see kTolerance).
    if (name.rfind("ceres-", 0) == 0 && meshes.size() >= 2) b->Complexity(benchmark::oAuto);
  }
  return true;
}

[[maybe_unused]] const bool kRegistered = RegisterSolveBenchmarks();

}  // namespace
}  // namespace jb::micro
