// SPDX-License-Identifier: MIT
// One newton-rtr iteration taken apart (solvers/methods/trust_region.cc), on the state that
// IterationCost/N times (flop_count_benchmark.cc): the 45-degree bend
// (curved-cantilever-45-600) at N elements, after two newton-rtr iterations from the reference
// state.
//
//   ./build/jointbench_micro --benchmark_filter=IterationPart
//
// IterationPart/<part>/N, one call of each step of an iteration:
//   assemble    TangentModel::Assemble: every term's gradient and Hessian, scattered into the
//               fixed pattern (K);
//   curvature   ChordRetraction::AddCurvature: the retraction's curvature C added to K;
//   factorize   StiffnessFactor::Factorize: S (K + C) S into the band and its LDL^T;
//   solve       StiffnessFactor::SolveScaled: the Newton step from the factor;
//   energy      TangentModel::Energy at the trial point;
//   retract     ChordRetraction::Retract: the trial point;
//   product     (K + C) p, the symmetric product of the model decrease (ModelDecrease);
//   all         the parts of an accepted Newton iteration one after the other, each reading
//               what the others left in the caches: assemble, curvature (once), factorize,
//               solve, retract. An accepted Newton step needs neither the energy pass (its
//               trial point's assembly gives the energy) nor the product (its model decrease
//               is g.p / 2): solvers/methods/trust_region.cc.
// `all` is what one accepted Newton iteration costs at least; IterationCost's measured time
// per iteration against it shows what the loop itself adds.
#include <benchmark/benchmark.h>

#include <memory>

#include "bench/cases/analytic_case.h"
#include "models/chord_retraction.h"
#include "models/tangent_model.h"
#include "solvers/linalg/stiffness_factor.h"
#include "solvers/solver.h"

namespace jb::micro {
namespace {

struct State {
  std::unique_ptr<Problem> problem;
  std::unique_ptr<TangentModel> tangent;
  std::unique_ptr<ChordRetraction> retraction;
  std::unique_ptr<StiffnessFactor> factor;
  VecX x, g, step;
  SparseMatrix H;
};

State Build(int elements) {
  State s;
  s.problem = std::make_unique<Problem>(MakeCase("curved-cantilever-45-600")->BuildScene(elements));
  s.x = s.problem->x_ref();
  SolverOptions o;
  o.max_iterations = 2;
  o.tolerance = 1e-300;
  MakeSolver("newton-rtr")->Solve(*s.problem, o, &s.x);
  s.tangent = std::make_unique<TangentModel>(*s.problem);
  s.retraction = std::make_unique<ChordRetraction>(*s.problem, s.tangent->pattern());
  s.factor = std::make_unique<StiffnessFactor>(*s.problem, s.tangent->pattern());
  s.tangent->Assemble(s.x, &s.g, &s.H);
  s.retraction->AddCurvature(s.x, s.g, &s.H);
  s.factor->Factorize(s.H, {});
  s.factor->SolveScaled(s.g, &s.step);
  s.step = -s.factor->ToTangent(s.step);
  return s;
}

enum class Part { kAssemble, kCurvature, kFactorize, kSolve, kEnergy, kRetract, kProduct, kAll };

void IterationPart(benchmark::State& state, Part part) {
  State s = Build(static_cast<int>(state.range(0)));
  VecX out(s.x.size()), trial(s.x.size());
  for (auto _ : state) {
    switch (part) {
      case Part::kAssemble:
        benchmark::DoNotOptimize(s.tangent->Assemble(s.x, &s.g, &s.H));
        break;
      case Part::kCurvature:  // in and out again, so that H stays K + C; counted as two
        s.retraction->AddCurvature(s.x, s.g, &s.H);
        s.retraction->AddCurvature(s.x, s.g, &s.H, -1.0);
        break;
      case Part::kFactorize:
        benchmark::DoNotOptimize(s.factor->Factorize(s.H, {}));
        break;
      case Part::kSolve:
        s.factor->SolveScaled(s.g, &out);
        break;
      case Part::kEnergy:
        benchmark::DoNotOptimize(s.tangent->Energy(s.x));
        break;
      case Part::kRetract:
        s.retraction->Retract(s.x, s.step, &trial);
        break;
      case Part::kProduct:
        out.noalias() = s.H.selfadjointView<Eigen::Lower>() * s.step;
        break;
      case Part::kAll:  // one after the other, as an accepted Newton iteration calls them
        s.tangent->Assemble(s.x, &s.g, &s.H);
        s.retraction->AddCurvature(s.x, s.g, &s.H);
        s.factor->Factorize(s.H, {});
        s.factor->SolveScaled(s.g, &out);
        s.retraction->Retract(s.x, s.step, &trial);
        break;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * s.problem->total_elements() *
                          (part == Part::kCurvature ? 2 : 1));
  state.counters["unknowns"] = s.problem->tangent_size();
}

#define JB_PART(name, part)                    \
  BENCHMARK_CAPTURE(IterationPart, name, part) \
      ->Arg(64)                                \
      ->Arg(1024)                              \
      ->Arg(4096)                              \
      ->Unit(benchmark::kMicrosecond)
JB_PART(assemble, Part::kAssemble);
JB_PART(curvature, Part::kCurvature);
JB_PART(factorize, Part::kFactorize);
JB_PART(solve, Part::kSolve);
JB_PART(energy, Part::kEnergy);
JB_PART(retract, Part::kRetract);
JB_PART(product, Part::kProduct);
JB_PART(all, Part::kAll);
#undef JB_PART

}  // namespace
}  // namespace jb::micro
