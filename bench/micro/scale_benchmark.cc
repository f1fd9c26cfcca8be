// SPDX-License-Identifier: MIT
// Time and peak memory against N up to 1e5 elements: a cantilever of length
// 1 under a unit tip force (EA = GA = 1e4, EI = GJ = 1, a Bisshopp-Drucker elastica), solved by
// each solver with default options from the reference state, one solve per size, sizes in
// increasing order:
//
//   ./build/jointbench_micro --benchmark_filter='Scale/newton-rtr'
//
// Counters: iterations, converged, peak_rss_mb (getrusage ru_maxrss of the process: the sizes
// run in increasing order, so each row's value is that size's peak or an earlier, smaller one),
// us_per_element_iteration (wall time / (N iterations)).
//
// Joints: ScaleJoints/<solver>/B, a chain of B beams of length 1 / B with 2 elements each and
// B - 1 pivot joints (cosine law, about d_1, kappa = B EI: the joints as compliant in bending as
// the beams), the same section and tip force: time and memory against the number of joints,
// counters as above plus joints and us_per_joint_iteration.
//
//   ./build/jointbench_micro --benchmark_filter='ScaleJoints/newton-rtr'
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <utility>

#include "models/problem.h"
#include "solvers/solver.h"
#include "tests/test_scenes.h"

namespace jb::micro {
namespace {

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kB on Linux
}

// One solve of `scene` by `name` per benchmark iteration, from the reference state, and the
// counters of the header; the time per iteration is divided by `units` (elements or joints),
// counter us_per_<unit>_iteration.
void SolveAndCount(benchmark::State& state, const std::string& name, const Scene& scene, int units,
                   const std::string& unit) {
  const Problem problem(scene);
  Report r;
  for (auto _ : state) {
    VecX x = problem.x_ref();
    r = MakeSolver(name)->Solve(problem, SolverOptions{}, &x);
  }
  state.counters["iterations"] = r.iterations;
  state.counters["converged"] = r.converged();
  state.counters["peak_rss_mb"] = PeakRssMb();
  state.counters["us_per_" + unit + "_iteration"] =
      r.iterations > 0 ? 1e6 * r.wall_seconds / (double(units) * r.iterations) : 0;
}

void Scale(benchmark::State& state, const std::string& name) {
  const int n = static_cast<int>(state.range(0));
  Scene s = testing::Chain(1, n, testing::IsoSection(1e4, 1e4, 1.0, 1.0));
  s.loads = {testing::Load(LoadType::kTipForce, 0, Vec3(0, -1, 0))};
  SolveAndCount(state, name, s, n, "element");
}

void ScaleJoints(benchmark::State& state, const std::string& name) {
  const int beams = static_cast<int>(state.range(0));
  Scene s = testing::Chain(beams, 2, testing::IsoSection(1e4, 1e4, 1.0, 1.0));
  for (BeamSpec& b : s.beams) b.length = 1.0 / beams;
  for (JointSpec& j : s.joints) j = JointSpec::Pivot(0, beams * 1.0, PivotLaw::kCosine);
  s.loads = {testing::Load(LoadType::kTipForce, beams - 1, Vec3(0, -1, 0))};
  state.counters["joints"] = beams - 1;
  SolveAndCount(state, name, s, beams - 1, "joint");
}

bool Register() {
  using Body = void (*)(benchmark::State&, const std::string&);
  const std::pair<std::string, Body> kinds[] = {{"Scale/", Scale}, {"ScaleJoints/", ScaleJoints}};
  for (const std::string& name : SolverNames())
    for (const auto& [prefix, body] : kinds)
      benchmark::RegisterBenchmark((prefix + name).c_str(), body, name)
          ->Arg(1000)
          ->Arg(10000)
          ->Arg(100000)
          ->Iterations(1)
          ->Unit(benchmark::kSecond);
  return true;
}
[[maybe_unused]] const bool kRegistered = Register();

}  // namespace
}  // namespace jb::micro
