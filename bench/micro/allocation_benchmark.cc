// SPDX-License-Identifier: MIT
// Heap allocations per iteration of the Newton-class solvers and the implicit flows (lean inner
// loops), counted by interposing malloc: jointbench_micro defines malloc,
// calloc, realloc, posix_memalign, aligned_alloc and memalign, which count and forward to
// glibc's __libc_* entry points, so that every allocation is seen (Eigen's aligned_malloc calls
// malloc directly, not operator new).
//
//   ./build/jointbench_micro --benchmark_filter=Allocations
//
// Allocations/<solver>/N, the 45-degree bend (bench/cases/curved_cantilever_case.cc, P = 600) at
// N elements, from the reference state with the iteration caps 2 and 4 (both solves stop at
// the cap): the counters
//   per_solve      allocations of the 2-iteration solve (set-up: the tangent pattern, the
//                  symbolic factorisation, the workspaces, the report's measure);
//   per_iteration  (allocations of the 4-iteration solve - those of the 2-iteration one) / 2.
// The process's one-off warm-up (solvers/warm_up.h) is run before counting. Measured values are
// in docs/performance.md. ceres-equilibrium is not listed: its phases do not stop at an
// iteration cap.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <memory>

#include "bench/cases/analytic_case.h"
#include "models/problem.h"
#include "solvers/solver.h"
#include "solvers/warm_up.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);

void* malloc(size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t m) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* memalign(size_t a, size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n) { return memalign(a, n); }
int posix_memalign(void** out, size_t a, size_t n) {
  *out = memalign(a, n);
  return *out ? 0 : 12;  // ENOMEM
}
}

namespace jb::micro {
namespace {

long AllocationsOfSolve(const Problem& p, const Solver& solver, int cap) {
  SolverOptions o;
  o.max_iterations = cap;
  o.tolerance = 1e-300;  // never stops before the cap
  VecX x = p.x_ref();
  WarmUpOnce(solver, p, o);  // the process's one-off warm-up (solvers/warm_up.h), not counted
  const long before = g_allocations.load();
  const Report r = solver.Solve(p, o, &x);
  const long used = g_allocations.load() - before;
  benchmark::DoNotOptimize(r.residual);
  return r.iterations == cap ? used : -1;
}

void BM_Allocations(benchmark::State& state, const std::string& name) {
  const int n = static_cast<int>(state.range(0));
  const Problem p(MakeCase("curved-cantilever-45-600")->BuildScene(n));
  const auto solver = MakeSolver(name);
  long two = 0, four = 0;
  for (auto _ : state) {
    two = AllocationsOfSolve(p, *solver, 2);
    four = AllocationsOfSolve(p, *solver, 4);
  }
  if (two < 0 || four < 0) {
    state.SkipWithError("the solve stopped before the iteration cap");
    return;
  }
  state.counters["per_solve"] = double(two);
  state.counters["per_iteration"] = double(four - two) / 2;
}

bool Register() {
  for (const char* name : {"newton-rtr", "gradient-flow-h1"}) {
    auto* b = benchmark::RegisterBenchmark((std::string("Allocations/") + name).c_str(),
                                           BM_Allocations, std::string(name));
    b->Arg(64)->Arg(1024)->Iterations(1)->Unit(benchmark::kMillisecond);
  }
  return true;
}

[[maybe_unused]] const bool kRegistered = Register();

}  // namespace
}  // namespace jb::micro
