// SPDX-License-Identifier: MIT
// Operation counts of the element kernels, to hold their times against (the time per
// iteration against an operation count):
//
//   ./build/jointbench_micro --benchmark_filter=FlopCount
//
// FlopCount/ElementGradient runs models/element_gradient.h once on a counting scalar (every
// +, -, *, / and every call of sqrt, sin, cos, exp, log, atan2 counted) at the configuration of
// stiffness_benchmark.cc and reports, per element:
//   gradient_flops   the scalar operations of the analytic gradient (functions counted as 1);
//   stiffness_flops  the operations of the closed-form element stiffness (gradient and
//                    Hessian, models/element_hessian_closed_form.h) on the same counting
//                    scalar, midpoint rule; stiffness_flops_helicoidal the same for the
//                    helicoidal kinematics;
//   stiffness_flops_forward  the midpoint gradient's operations in ceres::Jet<double, 12> (one
//   level of
//                    forward differentiation, ElementHessianAD, the test oracle): an add costs
//                    1 + 12, a multiply 1 + 3 * 12 (a b.v + b a.v), a divide 1 + 4 * 12, a
//                    function 1 + 2 * 12;
//   ldlt_flops_per_unknown  n b^2 / n for the banded LDL^T of the tangent (b the half
//                    bandwidth of TangentModel::pattern(), two_link_pivot at N = 1024).
// The wall time of the benchmark itself is meaningless (a counting scalar); the counters are
// the point.
//
// IterationCost/N holds one newton-rtr iteration against that count: the
// 45-degree bend (curved-cantilever-45-600) at N elements, from the reference state, solved
// with the iteration caps 2 and 4 (tolerance 0: both stop at the cap); the time of one
// iteration is half the difference of the two solve times (the fastest of 9 each), so set-up
// and the final measure cancel. Counters:
//   ops_per_iteration   N stiffness_flops (assembly, the closed form's own count)
//                       + n b^2 (banded LDL^T) + 4 n b (solve),
//                       n unknowns, b the pattern's half bandwidth (11: the band is stored
//                       padded to 12, whose zero row the count leaves out); the energy,
//                       retraction and curvature terms (a few hundred flops per element) are
//                       left out;
//   us_per_iteration    the measured time of one iteration;
//   gflops              ops_per_iteration / us_per_iteration;
//   gemm_gflops         Eigen's dense 96 x 96 matrix product on this machine (2 n^3 flops), the
//                       rate of well-vectorised code here;
//   ratio               us_per_iteration / (ops_per_iteration / gemm rate): how many times the
//                       iteration takes the time its operations would take at GEMM speed.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "bench/cases/analytic_case.h"
#include "bench/micro/micro_scenes.h"
#include "models/element_gradient.h"
#include "models/element_hessian_closed_form.h"
#include "models/tangent_model.h"
#include "solvers/linalg/banded_ldlt.h"
#include "solvers/solver.h"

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
inline Counted operator+(Counted a, Counted b) {
  ++g_counts.add;
  return a.v + b.v;
}
inline Counted operator-(Counted a, Counted b) {
  ++g_counts.add;
  return a.v - b.v;
}
inline Counted operator*(Counted a, Counted b) {
  ++g_counts.mul;
  return a.v * b.v;
}
inline Counted operator/(Counted a, Counted b) {
  ++g_counts.div;
  return a.v / b.v;
}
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
#define JB_COUNTED_FUNCTION(f)  \
  inline Counted f(Counted a) { \
    ++g_counts.fn;              \
    return std::f(a.v);         \
  }
JB_COUNTED_FUNCTION(sqrt)
JB_COUNTED_FUNCTION(sin)
JB_COUNTED_FUNCTION(cos)
JB_COUNTED_FUNCTION(exp)
JB_COUNTED_FUNCTION(log)
JB_COUNTED_FUNCTION(abs)
JB_COUNTED_FUNCTION(acos)
#undef JB_COUNTED_FUNCTION
inline Counted atan2(Counted a, Counted b) {
  ++g_counts.fn;
  return std::atan2(a.v, b.v);
}

}  // namespace
}  // namespace jb::micro

// Eigen's view of the counting scalar: the closed forms compute on Eigen 3 x 3 matrices of it.
template <>
struct Eigen::NumTraits<jb::micro::Counted> : Eigen::NumTraits<double> {
  using Real = jb::micro::Counted;
  using NonInteger = jb::micro::Counted;
  using Literal = jb::micro::Counted;
  using Nested = jb::micro::Counted;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};

namespace jb::micro {
namespace {

// The operations of one interior element gradient of the two-link chain, counted.
Counts CountElementGradient() {
  const Problem problem(TwoLinkPivot(64, Kinematics::kMidpoint));
  const VecX x = testing::RandomConfiguration(problem, 1e-2, 1);
  const Term* interior = nullptr;
  for (const Term& t : problem.terms())
    if (t.kind == TermKind::kElement && t.element > 0) interior = &t;
  Counted p[14], g[12];
  int k = 0;
  for (int b : interior->blocks)
    for (int i = 0; i < problem.blocks()[b].size; ++i) p[k++] = x[problem.blocks()[b].offset + i];
  g_counts = {};
  benchmark::DoNotOptimize(ElementGradient(interior->data, p, p + 3, p + 7, p + 10, g));
  return g_counts;
}

// The operations of one interior element stiffness in closed form (gradient and Hessian,
// models/element_hessian_closed_form.h), counted, at the same configuration.
Counts CountElementStiffness(Kinematics kinematics) {
  const Problem problem(TwoLinkPivot(64, kinematics));
  const VecX x = testing::RandomConfiguration(problem, 1e-2, 1);
  const Term* interior = nullptr;
  for (const Term& t : problem.terms())
    if (t.kind == TermKind::kElement && t.element > 0) interior = &t;
  Counted p[14], g[12], H[144];
  int k = 0;
  for (int b : interior->blocks)
    for (int i = 0; i < problem.blocks()[b].size; ++i) p[k++] = x[problem.blocks()[b].offset + i];
  g_counts = {};
  const ElementData& d = interior->data;
  if (kinematics == Kinematics::kMidpoint)
    benchmark::DoNotOptimize(closed_form::MidpointHessian(d, p, p + 3, p + 7, p + 10, g, H, false));
  else
    benchmark::DoNotOptimize(
        closed_form::HelicoidalHessian(d, p, p + 3, p + 7, p + 10, g, H, false));
  return g_counts;
}

double Flops(const Counts& c) { return c.add + c.mul + c.div + c.fn; }

// The gradient's operations in ceres::Jet<double, 12> (header): the forward-differentiation
// oracle's cost.
double StiffnessFlops(const Counts& c) {
  constexpr double d = 12;
  return c.add * (1 + d) + c.mul * (1 + 3 * d) + c.div * (1 + 4 * d) + c.fn * (1 + 2 * d);
}

void FlopCount(benchmark::State& state) {
  Counts c;
  for (auto _ : state) c = CountElementGradient();
  state.counters["adds"] = c.add;
  state.counters["muls"] = c.mul;
  state.counters["divs"] = c.div;
  state.counters["functions"] = c.fn;
  state.counters["gradient_flops"] = c.add + c.mul + c.div + c.fn;
  state.counters["stiffness_flops_forward"] = StiffnessFlops(c);
  state.counters["stiffness_flops"] = Flops(CountElementStiffness(Kinematics::kMidpoint));
  state.counters["stiffness_flops_helicoidal"] =
      Flops(CountElementStiffness(Kinematics::kHelicoidal));
  const Problem big(TwoLinkPivot(1024, Kinematics::kMidpoint));
  const TangentModel big_model(big);
  const int bandwidth = BandedLdlt::HalfBandwidth(big_model.pattern());
  state.counters["half_bandwidth"] = bandwidth;
  state.counters["ldlt_flops_per_unknown"] = double(bandwidth) * bandwidth;
}

BENCHMARK(FlopCount)->Iterations(1);

double GemmGflops() {
  const int n = 96;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n), B = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd C(n, n);
  double best = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 20; ++k) {
      C.noalias() = A * B;
      benchmark::DoNotOptimize(C.data());
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 20 * 2.0 * n * n * n / s / 1e9);
  }
  return best;
}

// The fastest of 9 solves: what the machine adds to a solve (page faults of its first-touched
// buffers, other processes) only adds time, so the minimum is the solve's own time; the median
// of 5 moved the difference of the two caps by a factor of 2 between runs on this project's
// machines.
double SolveSeconds(const Problem& p, int cap) {
  const auto solver = MakeSolver("newton-rtr");
  SolverOptions o;
  o.max_iterations = cap;
  o.tolerance = 1e-300;  // never reached: every solve stops at the cap
  double best = std::numeric_limits<double>::infinity();
  for (int rep = 0; rep < 9; ++rep) {
    VecX x = p.x_ref();
    const auto t0 = std::chrono::steady_clock::now();
    solver->Solve(p, o, &x);
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

void IterationCost(benchmark::State& state) {
  const int n_el = static_cast<int>(state.range(0));
  const Scene scene = MakeCase("curved-cantilever-45-600")->BuildScene(n_el);
  const Problem p(scene);
  const int b = BandedLdlt::HalfBandwidth(TangentModel(p).pattern());
  const double n = p.tangent_size();
  const double ops = n_el * Flops(CountElementStiffness(scene.kinematics)) + n * b * b + 4 * n * b;
  double per_iteration = 0;
  for (auto _ : state) per_iteration = (SolveSeconds(p, 4) - SolveSeconds(p, 2)) / 2;
  const double gemm = GemmGflops();
  state.counters["ops_per_iteration"] = ops;
  state.counters["us_per_iteration"] = 1e6 * per_iteration;
  state.counters["gflops"] = ops / per_iteration / 1e9;
  state.counters["gemm_gflops"] = gemm;
  state.counters["ratio"] = per_iteration / (ops / (gemm * 1e9));
}

BENCHMARK(IterationCost)
    ->Arg(64)
    ->Arg(1024)
    ->Arg(4096)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace jb::micro
