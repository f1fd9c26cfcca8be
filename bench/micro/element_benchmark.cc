// SPDX-License-Identifier: MIT
// Microbenchmarks of the element kernels: one interior element's
// energy and energy + Jacobian through the Ceres cost functions of models/terms.h, and the full
// EnergyModel::Gradient of a chain.
//
//   ./build/jointbench_micro --benchmark_format=json --benchmark_out=results/micro.json
//     --benchmark_filter='Element/|Gradient/'
//
// Element/<kinematics>/<form>: every interior element term of the two-link pivot chain
// (bench/micro/micro_scenes.h, 64 elements per beam, 126 interior elements) evaluated once per
// benchmark iteration, each through its own cost function, at one fixed configuration;
// items = elements, so `per_element` (and 1 / items_per_second) is the cost of one element.
//   potential            MakePotentialCost, energy only (1 residual: the term's share of J_0)
//   potential+jacobian   the same with its Jacobian row (3 + 4 + 3 + 4 entries)
//   squares              MakeSquaresCost, residuals only (12 midpoint / 7 helicoidal; the
//   sum-of-squares form, docs/design.md) squares+jacobian     the same with the residuals' Jacobian
//   (the ceres-energy kernel)
// Gradient/<kinematics>/N: EnergyModel::Gradient over the whole chain, N elements per beam
// (2N elements, 2 boundary terms and the joint term), complexity fitted in N.
#include <benchmark/benchmark.h>
#include <ceres/cost_function.h>

#include <array>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "bench/micro/micro_scenes.h"
#include "models/energy_model.h"
#include "models/problem.h"
#include "models/terms.h"

namespace jb::micro {
namespace {

constexpr int kElementsPerBeam = 64;
// Fixed input: x_ref perturbed by a tangent vector of entries in [-1e-2, 1e-2] (seed 1), so
// each element turns by about 1e-2 rad, as at an equilibrium with 64 elements per beam, and
// the rotation log takes its regular branch (the reference state, of zero relative rotation,
// would take the small-angle branch of models/rotation.h instead).
constexpr double kPerturbation = 1e-2;
constexpr unsigned kSeed = 1;

// The interior element terms of one assembled problem, with their cost functions and
// parameter pointers into one fixed configuration. Built once per kinematics.
struct ElementFixture {
  std::unique_ptr<Problem> problem;
  VecX x;
  std::vector<std::unique_ptr<ceres::CostFunction>> potential, squares;
  std::vector<std::array<const double*, 4>> params;  // r_n, q_n, r_{n+1}, q_{n+1}
};

std::unique_ptr<ElementFixture> BuildElementFixture(Kinematics kinematics) {
  auto f = std::make_unique<ElementFixture>();
  f->problem = std::make_unique<Problem>(TwoLinkPivot(kElementsPerBeam, kinematics));
  f->x = testing::RandomConfiguration(*f->problem, kPerturbation, kSeed);
  for (const Term& t : f->problem->terms()) {
    if (t.kind != TermKind::kElement || t.element == 0) continue;  // interior elements only
    f->potential.push_back(MakePotentialCost(*f->problem, t));
    f->squares.push_back(MakeSquaresCost(*f->problem, t));
    std::array<const double*, 4> p;
    for (int i = 0; i < 4; ++i) p[i] = f->x.data() + f->problem->blocks()[t.blocks[i]].offset;
    f->params.push_back(p);
  }
  return f;
}

const ElementFixture& GetElementFixture(Kinematics kinematics) {
  static std::map<Kinematics, std::unique_ptr<ElementFixture>> cache;
  auto& f = cache[kinematics];
  if (!f) f = BuildElementFixture(kinematics);
  return *f;
}

enum class Form { kPotential, kSquares };

void BM_Element(benchmark::State& state, Kinematics kinematics, Form form, bool with_jacobian) {
  const ElementFixture& f = GetElementFixture(kinematics);
  const auto& costs = form == Form::kPotential ? f.potential : f.squares;
  const int m = costs.front()->num_residuals();
  const std::array<int, 4> block_sizes = {3, 4, 3, 4};
  std::vector<double> residuals(m);
  std::array<std::vector<double>, 4> jacobian_storage;
  std::array<double*, 4> jacobians;
  for (int i = 0; i < 4; ++i) {
    jacobian_storage[i].resize(m * block_sizes[i]);
    jacobians[i] = jacobian_storage[i].data();
  }
  double** jac = with_jacobian ? jacobians.data() : nullptr;
  for (auto _ : state) {
    for (size_t e = 0; e < costs.size(); ++e) {
      const bool ok = costs[e]->Evaluate(f.params[e].data(), residuals.data(), jac);
      benchmark::DoNotOptimize(ok);
      benchmark::DoNotOptimize(residuals.data());
      if (with_jacobian) benchmark::DoNotOptimize(jacobian_storage[3].data());
      benchmark::ClobberMemory();
    }
  }
  const auto elements = static_cast<int64_t>(costs.size());
  state.SetItemsProcessed(state.iterations() * elements);
  // Seconds (CPU) per element: printed with an SI prefix (e.g. "250n" = 250 ns).
  state.counters["per_element"] =
      benchmark::Counter(static_cast<double>(state.iterations() * elements),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["residuals"] = m;
}

// One chain, its energy model and one fixed configuration per (kinematics, N).
struct GradientFixture {
  std::unique_ptr<Problem> problem;
  std::unique_ptr<EnergyModel> energy;
  VecX x, g;
};

GradientFixture& GetGradientFixture(Kinematics kinematics, int elements_per_beam) {
  static std::map<std::pair<Kinematics, int>, std::unique_ptr<GradientFixture>> cache;
  auto& f = cache[{kinematics, elements_per_beam}];
  if (!f) {
    f = std::make_unique<GradientFixture>();
    f->problem = std::make_unique<Problem>(TwoLinkPivot(elements_per_beam, kinematics));
    f->energy = std::make_unique<EnergyModel>(*f->problem);
    f->x = testing::RandomConfiguration(*f->problem, kPerturbation, kSeed);
    f->g.setZero(f->problem->tangent_size());  // preallocated: Gradient does not reallocate
  }
  return *f;
}

void BM_Gradient(benchmark::State& state, Kinematics kinematics) {
  const int n = static_cast<int>(state.range(0));
  GradientFixture& f = GetGradientFixture(kinematics, n);
  for (auto _ : state) {
    double e = f.energy->Gradient(f.x, &f.g);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(f.g.data());
    benchmark::ClobberMemory();
  }
  const int64_t elements = f.problem->total_elements();
  state.SetItemsProcessed(state.iterations() * elements);
  state.counters["per_element"] =
      benchmark::Counter(static_cast<double>(state.iterations() * elements),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetComplexityN(n);
}

// Repetitions give the medians to quote; short minimum times keep the
// whole file under a minute on a shared machine.
constexpr int kRepetitions = 5;

bool RegisterElementBenchmarks() {
  struct Variant {
    const char* name;
    Form form;
    bool jacobian;
  };
  const Variant variants[] = {{"potential", Form::kPotential, false},
                              {"potential+jacobian", Form::kPotential, true},
                              {"squares", Form::kSquares, false},
                              {"squares+jacobian", Form::kSquares, true}};
  for (Kinematics k : {Kinematics::kMidpoint, Kinematics::kHelicoidal}) {
    const std::string kin = KinematicsName(k);
    for (const Variant& v : variants)
      benchmark::RegisterBenchmark(("Element/" + kin + "/" + v.name).c_str(), BM_Element, k, v.form,
                                   v.jacobian)
          ->MinTime(0.1)
          ->Repetitions(kRepetitions)
          ->DisplayAggregatesOnly(true);
    benchmark::RegisterBenchmark(("Gradient/" + kin).c_str(), BM_Gradient, k)
        ->RangeMultiplier(4)
        ->Range(64, 4096)
        ->Unit(benchmark::kMicrosecond)
        ->MinTime(0.1)
        ->Repetitions(kRepetitions)
        ->DisplayAggregatesOnly(true)
        ->Complexity(benchmark::oN);
  }
  return true;
}

[[maybe_unused]] const bool kRegistered = RegisterElementBenchmarks();

}  // namespace
}  // namespace jb::micro
