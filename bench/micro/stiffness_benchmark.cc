// SPDX-License-Identifier: MIT
// Microbenchmarks of the exact tangent stiffness (models/tangent_model.h) and its sparse LDL^T
// (solvers/linalg/stiffness_factor.h):
//
//   ./build/jointbench_micro --benchmark_filter='Stiffness|TangentGradient|AssembleFactor'
//
// ElementStiffness/<kinematics>: every interior element of the two-link pivot chain (64
//   elements per beam, bench/micro/micro_scenes.h) through TermHessian, i.e. the 12 x 12 element
//   stiffness (models/element_hessian.h: the closed forms); items = elements, so
//   1 / items_per_second is the time of one element stiffness.
// ElementStiffness4/<kinematics>: the same elements four at a time (GatherFourElements,
//   ElementHessian4: the closed forms on the lanes of models/lanes.h, as the assembly computes
//   them, plus the transposition of their output that the assembly, which scatters from the
//   lanes, does not do); items = elements; shared_groups = the fraction of groups the lanes took.
// ElementStiffnessAD/<kinematics>: the same elements through the forward-differentiation oracle
//   (ElementHessianAD, one level of ceres::Jet<double, 12>), the cost the closed forms replace.
// FirstElementStiffness/chained|forward: the first element of each beam (node 0 the clamp's
//   frame or the pivot's child frame) through TermHessian or the oracle TermHessianAD; items =
//   elements.
// TangentGradient/<kinematics>: the analytic element gradient alone (TermGradient), per element.
// AssembleFactor/N: TangentModel::Assemble (all terms, scattered into the fixed sparse pattern)
//   plus the LDL^T factorisation with its inertia, two_link_pivot with N elements per beam.
//   Counters: unknowns, nonzeros of the lower triangle.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench/micro/micro_scenes.h"
#include "models/element_hessian.h"
#include "models/tangent_model.h"
#include "models/terms.h"
#include "solvers/linalg/stiffness_factor.h"

namespace jb::micro {
namespace {

constexpr double kPerturbation = 1e-2;  // as element_benchmark.cc: element turns ~1e-2 rad
constexpr unsigned kSeed = 1;

struct Fixture {
  std::unique_ptr<Problem> problem;
  VecX x;
  std::vector<const Term*> interior;
};

Fixture Build(int elements, Kinematics kinematics) {
  Fixture f;
  f.problem = std::make_unique<Problem>(TwoLinkPivot(elements, kinematics));
  f.x = testing::RandomConfiguration(*f.problem, kPerturbation, kSeed);
  for (const Term& t : f.problem->terms())
    if (t.kind == TermKind::kElement && t.element > 0) f.interior.push_back(&t);
  return f;
}

void ElementStiffness(benchmark::State& state, Kinematics kinematics) {
  const Fixture f = Build(64, kinematics);
  double g[14], H[14 * 14];
  for (auto _ : state) {
    for (const Term* t : f.interior) {
      benchmark::DoNotOptimize(TermHessian(*f.problem, *t, f.x, g, H));
      benchmark::ClobberMemory();
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(f.interior.size()));
}

// The problem's lane groups (Problem::lane_group); a group whose branches fall differently on
// its lanes (LanesDiverged) falls back on ElementHessian, element by element.
void ElementStiffness4(benchmark::State& state, Kinematics kinematics) {
  const Fixture f = Build(64, kinematics);
  const auto& terms = f.problem->terms();
  double e[4], g[4][12], H[4][144];
  long shared = 0, groups = 0, elements = 0;
  for (auto _ : state) {
    for (size_t t = 0; t < terms.size(); ++t) {
      FourElements four;
      if (!GatherFourElements(*f.problem, f.x, t, &four)) continue;
      const bool ok = ElementHessian4(four.d, four.r0, four.q0, four.r1, four.q1, e, g, H);
      shared += ok;
      ++groups;
      if (!ok)
        for (int k = 0; k < 4; ++k)
          e[k] = ElementHessian(*four.d[k], four.r0[k], four.q0[k], four.r1[k], four.q1[k], g[k],
                                H[k]);
      benchmark::DoNotOptimize(e);
      benchmark::ClobberMemory();
      elements += 4;
      t += 3;
    }
  }
  state.SetItemsProcessed(elements);
  state.counters["shared_groups"] = groups ? double(shared) / groups : 0;
}

void ElementStiffnessAD(benchmark::State& state, Kinematics kinematics) {
  const Fixture f = Build(64, kinematics);
  const auto& blocks = f.problem->blocks();
  double g[12], H[12 * 12];
  for (auto _ : state) {
    for (const Term* t : f.interior) {
      const double* p[4];
      for (int k = 0; k < 4; ++k) p[k] = f.x.data() + blocks[t->blocks[k]].offset;
      benchmark::DoNotOptimize(ElementHessianAD(t->data, p[0], p[1], p[2], p[3], g, H));
      benchmark::ClobberMemory();
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(f.interior.size()));
}

// The first element of each beam of the two-link chain (the clamp's and the pivot's child),
// through TermHessian (closed form chained through the frame's tangent map) or TermHessianAD
// (forward differentiation of the whole term gradient).
void FirstElementStiffness(benchmark::State& state, bool forward) {
  const Fixture f = Build(64, Kinematics::kMidpoint);
  std::vector<const Term*> first;
  for (const Term& t : f.problem->terms())
    if (t.kind == TermKind::kElement && t.element == 0) first.push_back(&t);
  double g[kMaxTermTangent], H[kMaxTermTangent * kMaxTermTangent];
  for (auto _ : state) {
    for (const Term* t : first) {
      benchmark::DoNotOptimize(forward ? TermHessianAD(*f.problem, *t, f.x, g, H)
                                       : TermHessian(*f.problem, *t, f.x, g, H));
      benchmark::ClobberMemory();
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(first.size()));
}

void TangentGradient(benchmark::State& state, Kinematics kinematics) {
  const Fixture f = Build(64, kinematics);
  double g[14];
  for (auto _ : state) {
    for (const Term* t : f.interior) {
      benchmark::DoNotOptimize(TermGradient(*f.problem, *t, f.x, g));
      benchmark::ClobberMemory();
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(f.interior.size()));
}

void AssembleFactor(benchmark::State& state) {
  const Fixture f = Build(static_cast<int>(state.range(0)), Kinematics::kMidpoint);
  const TangentModel model(*f.problem);
  StiffnessFactor factor(*f.problem, model.pattern());
  VecX g;
  SparseMatrix H;
  for (auto _ : state) {
    model.Assemble(f.x, &g, &H);
    benchmark::DoNotOptimize(factor.Factorize(H, {}));
  }
  state.counters["unknowns"] = f.problem->tangent_size();
  state.counters["nonzeros"] = static_cast<double>(model.pattern().nonZeros());
  state.SetItemsProcessed(state.iterations() * f.problem->total_elements());
  state.SetComplexityN(state.range(0));
}

BENCHMARK_CAPTURE(ElementStiffness, midpoint, Kinematics::kMidpoint);
BENCHMARK_CAPTURE(ElementStiffness, helicoidal, Kinematics::kHelicoidal);
BENCHMARK_CAPTURE(ElementStiffness4, midpoint, Kinematics::kMidpoint);
BENCHMARK_CAPTURE(ElementStiffness4, helicoidal, Kinematics::kHelicoidal);
BENCHMARK_CAPTURE(ElementStiffnessAD, midpoint, Kinematics::kMidpoint);
BENCHMARK_CAPTURE(ElementStiffnessAD, helicoidal, Kinematics::kHelicoidal);
BENCHMARK_CAPTURE(FirstElementStiffness, chained, false);
BENCHMARK_CAPTURE(FirstElementStiffness, forward, true);
BENCHMARK_CAPTURE(TangentGradient, midpoint, Kinematics::kMidpoint);
BENCHMARK_CAPTURE(TangentGradient, helicoidal, Kinematics::kHelicoidal);
BENCHMARK(AssembleFactor)
    ->RangeMultiplier(4)
    ->Range(64, 4096)
    ->Complexity(benchmark::oN)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace jb::micro
