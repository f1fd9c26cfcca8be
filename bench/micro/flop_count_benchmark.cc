// SPDX-License-Identifier: MIT
// Operation counts of the element kernels, to hold their times against (STYLE: the time per
// iteration against an operation count):
//
//   ./build/jointbench_micro --benchmark_filter=FlopCount
//
// FlopCount/ElementGradient runs models/element_gradient.h once on a counting scalar (every
// +, -, *, / and every call of sqrt, sin, cos, exp, log, atan2 counted) at the configuration of
// stiffness_benchmark.cc and reports, per element:
//   gradient_flops   the scalar operations of the analytic gradient (functions counted as 1);
//   stiffness_flops  the same operations in ceres::Jet<double, 12> (one level of forward
//                    differentiation, models/tangent_model.cc): an add costs 1 + 12, a multiply
//                    1 + 3 * 12 (a b.v + b a.v), a divide 1 + 4 * 12, a function 1 + 2 * 12;
//   ldlt_flops_per_unknown  n b^2 / n for the banded LDL^T of the tangent (b the half
//                    bandwidth of TangentModel::pattern(), two_link_pivot at N = 1024).
// The wall time of the benchmark itself is meaningless (a counting scalar); the counters are
// the point.
#include <benchmark/benchmark.h>

#include <cmath>

#include "bench/micro/micro_scenes.h"
#include "models/element_gradient.h"
#include "models/tangent_model.h"

namespace jb::micro {
namespace {

struct Counts {
  long add = 0, mul = 0, div = 0, fn = 0;
};
Counts g_counts;

// A double that counts what is done with it.
struct Counted {
  double v = 0;
  Counted() = default;
  Counted(double x) : v(x) {}  // NOLINT: implicit, as a scalar
  explicit operator double() const { return v; }
};
inline Counted operator+(Counted a, Counted b) { ++g_counts.add; return a.v + b.v; }
inline Counted operator-(Counted a, Counted b) { ++g_counts.add; return a.v - b.v; }
inline Counted operator*(Counted a, Counted b) { ++g_counts.mul; return a.v * b.v; }
inline Counted operator/(Counted a, Counted b) { ++g_counts.div; return a.v / b.v; }
inline Counted operator-(Counted a) { return -a.v; }
inline Counted& operator+=(Counted& a, Counted b) { return a = a + b; }
inline Counted& operator-=(Counted& a, Counted b) { return a = a - b; }
inline Counted& operator*=(Counted& a, Counted b) { return a = a * b; }
inline Counted& operator/=(Counted& a, Counted b) { return a = a / b; }
inline bool operator<(Counted a, Counted b) { return a.v < b.v; }
inline bool operator>(Counted a, Counted b) { return a.v > b.v; }
inline bool operator<=(Counted a, Counted b) { return a.v <= b.v; }
inline bool operator>=(Counted a, Counted b) { return a.v >= b.v; }
inline bool operator==(Counted a, Counted b) { return a.v == b.v; }
inline bool operator!=(Counted a, Counted b) { return a.v != b.v; }
#define JB_COUNTED_FUNCTION(f) \
  inline Counted f(Counted a) { ++g_counts.fn; return std::f(a.v); }
JB_COUNTED_FUNCTION(sqrt)
JB_COUNTED_FUNCTION(sin)
JB_COUNTED_FUNCTION(cos)
JB_COUNTED_FUNCTION(exp)
JB_COUNTED_FUNCTION(log)
JB_COUNTED_FUNCTION(abs)
JB_COUNTED_FUNCTION(acos)
#undef JB_COUNTED_FUNCTION
inline Counted atan2(Counted a, Counted b) { ++g_counts.fn; return std::atan2(a.v, b.v); }

void FlopCount(benchmark::State& state) {
  const Problem problem(TwoLinkPivot(64, Kinematics::kMidpoint));
  const VecX x = testing::RandomConfiguration(problem, 1e-2, 1);
  const Term* interior = nullptr;
  for (const Term& t : problem.terms())
    if (t.kind == TermKind::kElement && t.element > 0) interior = &t;
  Counted p[14], g[12];
  int k = 0;
  for (int b : interior->blocks)
    for (int i = 0; i < problem.blocks()[b].size; ++i) p[k++] = x[problem.blocks()[b].offset + i];
  for (auto _ : state) {
    g_counts = {};
    benchmark::DoNotOptimize(ElementGradient(interior->data, p, p + 3, p + 7, p + 10, g));
  }
  const Counts c = g_counts;
  constexpr double kDirections = 12;
  state.counters["adds"] = c.add;
  state.counters["muls"] = c.mul;
  state.counters["divs"] = c.div;
  state.counters["functions"] = c.fn;
  state.counters["gradient_flops"] = c.add + c.mul + c.div + c.fn;
  state.counters["stiffness_flops"] = c.add * (1 + kDirections) + c.mul * (1 + 3 * kDirections) +
                                      c.div * (1 + 4 * kDirections) +
                                      c.fn * (1 + 2 * kDirections);
  const Problem big(TwoLinkPivot(1024, Kinematics::kMidpoint));
  const SparseMatrix& pattern = TangentModel(big).pattern();
  int bandwidth = 0;
  for (int j = 0; j < pattern.outerSize(); ++j)
    for (int q = pattern.outerIndexPtr()[j]; q < pattern.outerIndexPtr()[j + 1]; ++q)
      bandwidth = std::max(bandwidth, pattern.innerIndexPtr()[q] - j);
  state.counters["half_bandwidth"] = bandwidth;
  state.counters["ldlt_flops_per_unknown"] = double(bandwidth) * bandwidth;
}

BENCHMARK(FlopCount)->Iterations(1);

}  // namespace
}  // namespace jb::micro
