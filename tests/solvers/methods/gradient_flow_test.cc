// SPDX-License-Identifier: MIT
// gradient-flow-l2 and gradient-flow-h1 (docs/solvers.md) against independent expectations:
//   * the metric: G and G^{-1} are inverse, G is symmetric positive definite, and in h1 a
//     rigid turn of the chain downstream of a pivot costs only the joint's weight;
//   * both flows reach the equilibrium of ceres-energy on a two-link pivot chain;
//   * the energy never increases over accepted steps; slides never leave their stops and end
//     on the stop of the closed form Delta = min(F.c / kappa, B);
//   * mesh independence of h1 (iteration count flat in N), growth of l2 (about N^2);
//   * options validation and the stopping rules.
// The flows take thousands of steps: the tests pass max_iterations explicitly (the shared
// default, 2000, is left alone).
#include "solvers/methods/gradient_flow.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "models/energy_model.h"
#include "solvers/measure/force_residual.h"
#include "solvers/stops/slide_stops.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

// The brief's two-link chain: EA = GA = 1e3, EI = GJ = 1, cosine pivot kappa = 2 about
// director 1 (world z), tip force [0, -1, 0].
Scene TwoLinkPivot(int elements) {
  Scene s = Chain(2, elements, IsoSection(1e3, 1e3, 1.0, 1.0));
  s.joints[0] = JointSpec::Pivot(0, 2.0, PivotLaw::kCosine);
  s.loads = {Load(LoadType::kTipForce, 1, Vec3(0, -1, 0))};
  return s;
}

// Two links on a space-fixed prismatic joint along x; the axial force 1 would slide it by
// 1 / kappa = 0.2 > B = 0.1, so the stop is active.
constexpr double kStop = 0.1;
Scene PrismaticAtStop() {
  Scene s = Chain(2, 4, IsoSection(1e3, 1e3, 1.0, 1.0));
  s.joints[0] = JointSpec::Prismatic(Vec3::UnitX(), 5.0, kStop, false);
  s.loads = {Load(LoadType::kTipForce, 1, Vec3(1.0, -0.2, 0))};
  return s;
}

// Every joint type, a pivot support and a reversed axis (as tests/models/problem_test.cc).
Scene MixedChain() {
  Scene s = Chain(3, 3, IsoSection(1e3, 5e2, 2.0, 1.5));
  s.support.type = SupportType::kPivot;
  s.support.axis_W = Vec3(0, 0, -1);
  s.joints = {JointSpec::Cylindrical(0, 1.0, Vec3(1, 0, 0), 30, 0.5, PivotLaw::kLinear),
              JointSpec::Prismatic(Vec3(0, 1, 1), 20, 0.4, true)};
  s.beams[1].rotation = Eigen::AngleAxisd(0.4, Vec3::UnitX()).toRotationMatrix();
  s.loads = {Load(LoadType::kTipForce, 2, Vec3(0.1, 0.2, 0.3))};
  return s;
}

Scene Cantilever(int elements) {
  Scene s = Chain(1, elements, IsoSection(1e3, 1e3, 1.0, 1.0));
  s.loads = {Load(LoadType::kTipForce, 0, Vec3(0, -1, 0))};
  return s;
}

struct Outcome {
  VecX x;
  Report report;
};

Outcome Solve(const Problem& p, const Solver& solver, double tolerance, int max_iterations,
              bool trajectory = false, const std::string& integrator = "implicit",
              const std::string& metric = "report") {
  Outcome r{p.x_ref(), {}};
  SolverOptions o;
  o.tolerance = tolerance;
  o.max_iterations = max_iterations;
  // No time cap (the explicit l2 default, 8 s, is for users): the iteration cap decides, on any
  // machine and load; ctest's TIMEOUT bounds the test.
  o.max_seconds = 1e9;
  o.record_trajectory = trajectory;
  // Only when not the default: the helper also runs ceres-energy, which has neither option, and
  // metric is an option of gradient-flow-h1 only.
  if (integrator != "implicit") o.values.Set("integrator", integrator);
  if (metric != "report") o.values.Set("metric", metric);
  r.report = solver.Solve(p, o, &r.x);
  return r;
}

// kStiffness is gradient-flow-h1 with `metric: stiffness`.
Outcome SolveFlow(const Problem& p, FlowMetric m, double tolerance, int max_iterations,
                  bool trajectory = false, const std::string& integrator = "implicit") {
  const FlowMetric solver = m == FlowMetric::kL2 ? FlowMetric::kL2 : FlowMetric::kH1;
  return Solve(p, GradientFlowSolver(solver), tolerance, max_iterations, trajectory, integrator,
               m == FlowMetric::kStiffness ? "stiffness" : "report");
}

const char* Name(FlowMetric m) {
  return m == FlowMetric::kL2 ? "l2" : m == FlowMetric::kH1 ? "h1" : "h1-stiffness";
}
constexpr FlowMetric kAllMetrics[] = {FlowMetric::kL2, FlowMetric::kH1, FlowMetric::kStiffness};
const char* const kIntegrators[] = {"implicit", "explicit"};

class FlowMetricTest : public ::testing::TestWithParam<FlowMetric> {};

// Contract of FlowMetricWorkspace at a random point of K, with and without a held slide.
TEST_P(FlowMetricTest, InverseSymmetricPositiveDefinite) {
  Problem p(MixedChain());
  FlowMetricWorkspace metric(p, GetParam());
  const VecX x = RandomConfiguration(p, 0.3, 7);
  const std::vector<int> coords = metric.coordinate_blocks();
  ASSERT_EQ(coords.size(), 4u);  // support angle, cylindrical angle and slide, prismatic slide
  std::mt19937 gen(3);
  std::normal_distribution<double> n(0, 1);
  auto random = [&] {
    VecX v(p.tangent_size());
    for (int i = 0; i < v.size(); ++i) v[i] = n(gen);
    return v;
  };
  for (bool hold : {false, true}) {
    std::vector<bool> held(coords.size(), false);
    held[3] = hold;
    metric.SetPoint(x, held);
    const int t_held = p.blocks()[coords[3]].tangent_offset;
    VecX a = random(), b = random(), Ga, Gb, back;
    if (hold) a[t_held] = b[t_held] = 0;
    metric.Apply(a, &Ga);
    metric.Apply(b, &Gb);
    metric.ApplyInverse(Ga, &back);
    EXPECT_LT((back - a).lpNorm<Eigen::Infinity>(), 1e-10 * a.lpNorm<Eigen::Infinity>());
    EXPECT_NEAR(a.dot(Gb), b.dot(Ga), 1e-12 * std::abs(a.dot(Gb)) + 1e-14);
    EXPECT_GT(a.dot(Ga), 0);
    VecX Ginv_w;
    metric.ApplyInverse(random(), &Ginv_w);
    if (hold) {
      EXPECT_EQ(Ginv_w[t_held], 0.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Metrics, FlowMetricTest,
                         ::testing::Values(FlowMetric::kL2, FlowMetric::kH1),
                         [](const auto& info) { return std::string(Name(info.param)); });

// h1 in the coordinates relative to the joints: turning the child beam's frames about the pivot
// axis together with the joint angle costs 2 l_down / L (rotations only), independent of N,
// where the joint made simply rigid in the metric would charge the stiffness 2 L / h.
TEST(FlowMetric, TurnAboutAPivotCostsOnlyItsWeight) {
  for (int elements : {4, 32}) {
    Problem p(TwoLinkPivot(elements));
    FlowMetricWorkspace metric(p, FlowMetric::kH1);
    const VecX x = RandomConfiguration(p, 0.2, 11);
    metric.SetPoint(x);
    const auto& blocks = p.blocks();
    const BeamLayout& b1 = p.beams()[0];
    const double* q = x.data() + blocks[b1.QuaternionBlock(b1.elements)].offset;
    const Vec3 axis_W = Quat(q[0], q[1], q[2], q[3]).normalized() * Vec3::UnitX();  // d_1
    VecX xi = VecX::Zero(p.tangent_size()), G_xi;
    xi[blocks[p.joint_layout(0).coord_blocks[0]].tangent_offset] = 1.0;
    const BeamLayout& b2 = p.beams()[1];
    for (int n = 1; n <= b2.elements; ++n)
      xi.segment<3>(blocks[b2.QuaternionBlock(n)].tangent_offset) = axis_W;
    metric.Apply(xi, &G_xi);
    EXPECT_NEAR(xi.dot(G_xi), 2.0 * 1.0 / 2.0, 1e-12) << elements;  // l_down = 1, L = 2
  }
}

// 1. Both flows reach the equilibrium of ceres-energy (same discrete problem).
TEST(GradientFlow, TwoLinkPivotReachesTheEquilibriumOfCeresEnergy) {
  Problem p(TwoLinkPivot(4));
  const Outcome ref = Solve(p, *MakeSolver("ceres-energy"), 1e-10, 2000);
  ASSERT_TRUE(ref.report.converged()) << ref.report.FullReport();
  const Vec3 tip_ref = NodeFrames(p, ref.x)[1].back().r_W;
  ASSERT_GT(std::abs(tip_ref.y()), 0.3);  // a large deflection, not the reference state
  for (const char* integrator : kIntegrators)
    for (FlowMetric m : kAllMetrics) {
      // The explicit flow in the fixed reference stiffness is not objective: under the large
      // rotation of this chain it stalls (see the header of solvers/methods/gradient_flow.h).
      if (m == FlowMetric::kStiffness && std::string(integrator) == "explicit") continue;
      const Outcome r = SolveFlow(p, m, 1e-8, 200000, false, integrator);
      ASSERT_TRUE(r.report.converged()) << Name(m) << " " << integrator << "\n"
                                        << r.report.FullReport();
      EXPECT_LE(r.report.residual, 1e-8);
      const Vec3 tip = NodeFrames(p, r.x)[1].back().r_W;
      EXPECT_LT((tip - tip_ref).norm(), 1e-6) << Name(m) << " " << integrator;
      EXPECT_GE(r.report.energy_evaluations, 1);
      EXPECT_GE(r.report.gradient_evaluations, r.report.iterations);
      EXPECT_LT(r.report.quaternion_drift, 1e-14);
      std::printf(
          "two-link pivot, 4 + 4 elements, %s, %s: %d iterations, %ld energy and %ld gradient "
          "evaluations\n",
          Name(m), integrator, r.report.iterations, r.report.energy_evaluations,
          r.report.gradient_evaluations);
    }
}

// Cross-validation on every joint type, law and support: h1 reaches the nodes of ceres-energy.
using Case = NamedScene;

std::vector<Case> JointCases() { return JointScenes(3); }

class H1OnEveryJoint : public ::testing::TestWithParam<Case> {};

TEST_P(H1OnEveryJoint, ReachesTheNodesOfCeresEnergy) {
  Problem p(GetParam().scene);
  const Outcome ref = Solve(p, *MakeSolver("ceres-energy"), 1e-11, 2000);
  ASSERT_TRUE(ref.report.converged());
  for (const char* integrator : kIntegrators) {
    const Outcome r = SolveFlow(p, FlowMetric::kH1, 1e-9, 100000, false, integrator);
    ASSERT_TRUE(r.report.converged()) << integrator << "\n" << r.report.FullReport();
    const auto f = NodeFrames(p, r.x), f_ref = NodeFrames(p, ref.x);
    for (size_t b = 0; b < f.size(); ++b)
      for (size_t n = 0; n < f[b].size(); ++n) {
        EXPECT_LT((f[b][n].r_W - f_ref[b][n].r_W).norm(), 1e-7)
            << integrator << " " << b << " " << n;
        EXPECT_LT(f[b][n].q.angularDistance(f_ref[b][n].q), 1e-7)
            << integrator << " " << b << " " << n;
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Joints, H1OnEveryJoint, ::testing::ValuesIn(JointCases()),
                         [](const auto& info) { return info.param.name; });

// 2. The energy never increases over accepted steps, down to the residual 1e-8.
TEST(GradientFlow, EnergyNeverIncreases) {
  for (const char* integrator : kIntegrators)
    for (FlowMetric m : {FlowMetric::kL2, FlowMetric::kH1}) {
      Problem p(TwoLinkPivot(4));
      const Outcome r = SolveFlow(p, m, 1e-8, 200000, true, integrator);
      ASSERT_TRUE(r.report.converged()) << Name(m);
      const auto& e = r.report.energy_trajectory;
      ASSERT_EQ(e.size(), static_cast<size_t>(r.report.iterations) + 1);
      ASSERT_EQ(r.report.residual_trajectory.size(), e.size());
      EXPECT_NEAR(e.front(), 0.0, 1e-15);  // J_0(x_ref) = 0, to the rounding of the offset
      for (size_t k = 1; k < e.size(); ++k) ASSERT_LE(e[k], e[k - 1]) << Name(m) << " step " << k;
      EXPECT_LT(e.back(), -0.9);
      // The recorded energy is the evaluated J_0 up to its rounding (see Backtrack).
      EXPECT_NEAR(e.back(), r.report.energy, 1e-13);
      EXPECT_EQ(r.report.residual_trajectory.back(), r.report.residual);
    }
}

// 3. Slides stay inside [-B, B] at every iterate and end on the stop.
TEST(GradientFlow, SlideStaysWithinItsStopAndEndsOnIt) {
  Problem p(PrismaticAtStop());
  const Block& slide = p.blocks()[p.joint_layout(0).coord_blocks[0]];
  const Outcome ref = Solve(p, *MakeSolver("ceres-energy"), 1e-10, 2000);
  ASSERT_TRUE(ref.report.converged());
  for (const char* integrator : kIntegrators)
    for (FlowMetric m : {FlowMetric::kL2, FlowMetric::kH1}) {
      GradientFlowSettings settings;
      double worst = 0, largest_slide = 0;
      int calls = 0;
      settings.observer = [&](int, const VecX& x) {
        ++calls;
        worst = std::max(worst, BoundViolation(p, x));
        largest_slide = std::max(largest_slide, x[slide.offset]);
      };
      const Outcome r = Solve(p, GradientFlowSolver(m, settings), 1e-8, 200000, false, integrator);
      ASSERT_TRUE(r.report.converged()) << Name(m) << "\n" << r.report.FullReport();
      EXPECT_EQ(calls, r.report.iterations + 1);
      EXPECT_EQ(worst, 0.0) << Name(m);
      EXPECT_EQ(r.report.bound_violation, 0.0);
      EXPECT_NEAR(r.x[slide.offset], kStop, 1e-12) << Name(m);  // min(F.c / kappa, B) = B
      EXPECT_LE(largest_slide, kStop);
      EXPECT_TRUE(AtBound(slide, r.x[slide.offset]));
      EXPECT_LT((NodeFrames(p, r.x)[1].back().r_W - NodeFrames(p, ref.x)[1].back().r_W).norm(),
                1e-6);
    }
}

// 4. Mesh independence of h1; l2 grows like 1/h^2. L2 is run at a looser tolerance (its count at
// N = 32 and 1e-8 is 2.4e5 steps).
TEST(GradientFlow, H1IterationCountIsMeshIndependentL2IsNot) {
  auto count = [](int elements, FlowMetric m, double tolerance) {
    Problem p(Cantilever(elements));
    const Outcome r = SolveFlow(p, m, tolerance, 400000, false, "explicit");
    EXPECT_TRUE(r.report.converged()) << Name(m) << " N = " << elements;
    std::printf("cantilever, tip force, %s, N = %d, tolerance %g: %d iterations\n", Name(m),
                elements, tolerance, r.report.iterations);
    return r.report.iterations;
  };
  const int h1_16 = count(16, FlowMetric::kH1, 1e-8), h1_64 = count(64, FlowMetric::kH1, 1e-8);
  EXPECT_LT(h1_64, 2 * h1_16);
  EXPECT_LT(h1_16, 2 * h1_64);
  const int l2_8 = count(8, FlowMetric::kL2, 1e-4), l2_32 = count(32, FlowMetric::kL2, 1e-4);
  // Measured 5.7e3 and 7.4e4 (x13, N^1.85); asserted with a margin of two.
  EXPECT_GT(l2_32, 6 * l2_8);
  std::printf("observed growth of l2: N^%.2f; h1: N^%.2f\n",
              std::log(double(l2_32) / l2_8) / std::log(4.0),
              std::log(double(h1_64) / h1_16) / std::log(4.0));
}

// 4b. The implicit integrator (solvers/methods/implicit_flow.h): the number of steps does not grow
// with N for any metric, and the tail is Newton's (1 / tau = O(|dJ_0|)): quadratic.
TEST(GradientFlow, ImplicitStepsAreMeshIndependentAndEndQuadratically) {
  for (FlowMetric m : kAllMetrics) {
    int counts[2];
    for (int i = 0; i < 2; ++i) {
      const int n = i == 0 ? 8 : 128;
      Problem p(TwoLinkPivot(n));
      const Outcome r = SolveFlow(p, m, 1e-12, 5000, true);
      ASSERT_TRUE(r.report.converged()) << Name(m) << " N = " << n;
      counts[i] = r.report.iterations;
      const auto& t = r.report.residual_trajectory;
      ASSERT_GE(t.size(), 3u);
      // From the first residual below 1e-2 to the tolerance 1e-12 in at most 5 steps (order 2
      // with a constant up to 100 needs 4; a linear rate of 0.1 would need 10).
      size_t first = 0;
      while (first < t.size() && !(t[first] < 1e-2)) ++first;
      const int tail = static_cast<int>(t.size() - 1 - first);
      EXPECT_LE(tail, 5) << Name(m) << " N = " << n;
      std::printf("two-link pivot, implicit %s, N = %d + %d: %d steps, %d from 1e-2 to 1e-12\n",
                  Name(m), n, n, counts[i], tail);
    }
    EXPECT_LT(counts[1], 2 * counts[0]) << Name(m);
  }
}

// 5. Options are validated before anything runs.
TEST(GradientFlow, InvalidOptionsAreRejected) {
  Problem p(Cantilever(4));
  for (FlowMetric m : {FlowMetric::kL2, FlowMetric::kH1}) {
    for (double tol : {0.0, -1e-8, std::nan("")}) {
      VecX x = p.x_ref();
      SolverOptions o;
      o.tolerance = tol;
      const Report r = GradientFlowSolver(m).Solve(p, o, &x);
      EXPECT_EQ(r.status, SolverStatus::kInvalidInput) << Name(m) << " " << tol;
      EXPECT_FALSE(r.message.empty());
      EXPECT_EQ(r.iterations, 0);
    }
  }
}

TEST(GradientFlow, StopsOnIterationAndTimeLimits) {
  Problem p(Cantilever(8));
  const Outcome r = SolveFlow(p, FlowMetric::kL2, 1e-10, 7, false, "explicit");
  EXPECT_EQ(r.report.status, SolverStatus::kMaxIterations);
  EXPECT_EQ(r.report.iterations, 7);
  VecX x = p.x_ref();
  SolverOptions o;
  o.max_seconds = 1e-9;
  const Report t = GradientFlowSolver(FlowMetric::kH1).Solve(p, o, &x);
  EXPECT_EQ(t.status, SolverStatus::kMaxTime);
}

// Below the rounding floor of the gradient no step decreases the energy: the flow says so and
// stops, having got as far as double precision allows.
TEST(GradientFlow, ReportsTheDoublePrecisionFloor) {
  Problem p(Cantilever(4));
  for (const char* integrator : kIntegrators) {
    const Outcome r = SolveFlow(p, FlowMetric::kH1, 1e-300, 100000, false, integrator);
    EXPECT_EQ(r.report.status, SolverStatus::kFailed) << integrator;
    EXPECT_NE(r.report.message.find("cannot be decreased further at double precision"),
              std::string::npos)
        << integrator << ": " << r.report.message;
    EXPECT_LT(r.report.residual, 1e-11) << integrator;
  }
}

TEST(GradientFlow, RegisteredUnderTheDesignNames) {
  for (const char* name : {"gradient-flow-l2", "gradient-flow-h1"}) {
    const auto solver = MakeSolver(name);
    ASSERT_NE(solver, nullptr) << name;
    EXPECT_EQ(solver->Name(), name);
  }
}

}  // namespace
}  // namespace jb
