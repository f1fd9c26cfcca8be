// SPDX-License-Identifier: MIT
// Richardson extrapolation (solvers/analyses/extrapolation.h) against independent expectations:
//   * the extrapolated tip converges at order 4 (the midpoint rule's error is even in h) on
//     pure bending (Euler's circle), the Bisshopp-Drucker cantilever, the elastica and the
//     45-degree bend (their closed forms or shooting references, bench/cases);
//   * the error estimate |x_2N - x_N| / 3 is the error of the 2N solution within a factor 2;
//   * the prolonged coarse solution is a good start: the 2N solve takes a few Newton steps;
//   * three levels (N, 2N, 4N) reach order 6 on pure bending's max nodal error (the whole
//     extrapolated state, cubic interpolation of the correction between shared nodes), the
//     elastica and the 45-degree bend, and their estimate bounds the extrapolated tip's error;
//   * the Richardson weights are the closed forms and cancel h^2 ... h^(2(L-1)) exactly;
//   * the CLI writes the contract keys.
#include "solvers/analyses/extrapolation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench/cases/analytic_case.h"

namespace jb {
namespace {

// The case's own error measure evaluated at the extrapolated tip: the 2N solution with the
// tip node of its (single) beam moved there. Valid for the cases whose error is the tip's.
double ExtrapolatedError(const AnalyticCase& c, const Scene& scene, const ExtrapolationResult& r) {
  const Problem fine(RefinedScene(scene, 0));
  VecX x = r.x_fine();
  const BeamLayout& b = fine.beams().back();
  x.segment<3>(fine.blocks()[b.PositionBlock(b.elements)].offset) = r.beams.back().tip_position;
  return c.Error(fine, x);
}

struct Level {
  double extrapolated, estimate, fine;
};

Level Solve(const AnalyticCase& c, int n) {
  const Scene scene = c.BuildScene(n);
  SolverOptions o;
  o.tolerance = 1e-13;
  const auto solver = MakeSolver("newton-rtr");
  const ExtrapolationResult r = SolveExtrapolated(
      scene, {}, *solver, o, [&c](const Problem& p) { return c.InitialGuess(p); });
  EXPECT_TRUE(r.converged()) << c.Name() << " N = " << n << "\n"
                             << r.coarse().FullReport() << r.fine().FullReport();
  // The prolonged coarse solution is a better start than the coarse problem's own.
  EXPECT_LT(r.fine().iterations, r.coarse().iterations) << c.Name() << " N = " << n;
  std::printf("  N = %d: %d iterations, 2N: %d from the prolongation\n", n, r.coarse().iterations,
              r.fine().iterations);
  // The estimate restricted to the case's measure (the tip position, |dr| / total length):
  // |r_2N - r_N| / 3; error_estimate is the max of it and of the directors' part.
  const Problem coarse(scene), fine(RefinedScene(scene, 0));
  const Vec3 tip_c = NodeFrames(coarse, r.states[0]).back().back().r_W;
  const Vec3 tip_f = NodeFrames(fine, r.x_fine()).back().back().r_W;
  const double estimate = (tip_f - tip_c).norm() / 3 / scene.TotalLength();
  EXPECT_GE(r.error_estimate * fine.length_scale() / scene.TotalLength(),
            (tip_f - tip_c).lpNorm<Eigen::Infinity>() / 3 / scene.TotalLength() * (1 - 1e-12));
  return {ExtrapolatedError(c, scene, r), estimate, c.Error(fine, r.x_fine())};
}

class ExtrapolationOrder : public ::testing::TestWithParam<const char*> {};

TEST_P(ExtrapolationOrder, IsFourAndTheEstimateIsTheFineError) {
  const auto c = MakeCase(GetParam());
  ASSERT_NE(c, nullptr);
  const Level a = Solve(*c, 16), b = Solve(*c, 32);
  const double order = std::log2(a.extrapolated / b.extrapolated);
  std::printf(
      "%s: extrapolated error %.3g (16/32), %.3g (32/64), order %.2f; 2N error %.3g, "
      "estimate %.3g\n",
      GetParam(), a.extrapolated, b.extrapolated, order, b.fine, b.estimate);
  EXPECT_GT(order, 3.5);
  EXPECT_LT(order, 4.6);
  for (const Level& l : {a, b}) {
    EXPECT_GT(l.estimate, 0.5 * l.fine) << GetParam();
    EXPECT_LT(l.estimate, 2.0 * l.fine) << GetParam();
    EXPECT_LT(l.extrapolated, 0.1 * l.fine) << GetParam();
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ExtrapolationOrder,
                         ::testing::Values("cantilever-tip-load-1", "elastica-90",
                                           "curved-cantilever-45-600"));

// Pure bending by an end moment: the nodes lie on Euler's circle of radius EI / M at the exact
// arc length in the continuum; the tip of data/scenes/cantilever_moment.yaml (half a turn) is
// at (0, 2 L / pi, 0).
TEST(Extrapolation, PureBendingTipAtOrderFour) {
  double e[2];
  for (int i = 0; i < 2; ++i) {
    const Scene scene = MakeCase("pure-bending-quarter")->BuildScene(16 << i);
    SolverOptions o;
    o.tolerance = 1e-13;
    const ExtrapolationResult r = SolveExtrapolated(scene, {}, *MakeSolver("newton-rtr"), o);
    ASSERT_TRUE(r.converged());
    const double k = M_PI / 2;  // a quarter turn of a unit beam: k L = pi / 2
    const Vec3 exact(std::sin(k) / k, (1 - std::cos(k)) / k, 0);
    e[i] = (r.beams[0].tip_position - exact).norm();
    // The extrapolated directors are a rotation: the tip turned by k L about z.
    const Mat3& D = r.beams[0].tip_directors;
    EXPECT_LT((D.transpose() * D - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(D.determinant(), 1.0, 1e-14);
  }
  std::printf("pure bending: extrapolated tip error %.3g (16/32), %.3g (32/64), order %.2f\n", e[0],
              e[1], std::log2(e[0] / e[1]));
  EXPECT_NEAR(std::log2(e[0] / e[1]), 4.0, 0.3);
}

TEST(Extrapolation, CliWritesTheContractKeys) {
  const std::string out = ::testing::TempDir() + "jb_extrapolate.json";
  std::remove(out.c_str());
  const std::string cmd = std::string(JB_BINARY) +
                          " solve " JB_SOURCE_DIR
                          "/data/scenes/two_link_pivot.yaml --elements 8 --extrapolate --json " +
                          out + " 2>/dev/null";
  ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["beams"][0]["elements"], 16);  // the 2N solution
  const auto& x = j["extrapolated"];
  ASSERT_EQ(x["beams"].size(), 2u);
  EXPECT_EQ(x["beams"][1]["id"], "b2");
  EXPECT_EQ(x["beams"][1]["tip"]["position"].size(), 3u);
  EXPECT_EQ(x["beams"][1]["tip"]["directors"].size(), 3u);
  ASSERT_EQ(x["joints"].size(), 1u);
  EXPECT_TRUE(x["joints"][0].contains("angle"));
  EXPECT_TRUE(x["joints"][0].contains("slide"));
  // The estimate is |x_2N - x_N| / 3 of the quantities above; the 2N and extrapolated tips
  // differ by about it (x_e - x_2N = (x_2N - x_N) / 3).
  const double e = x["error_estimate"].get<double>();
  EXPECT_GT(e, 0);
  double d = 0;
  for (int i = 0; i < 3; ++i)
    d = std::max(d, std::abs(x["beams"][1]["tip"]["position"][i].get<double>() -
                             j["beams"][1]["tip"]["position"][i].get<double>()));
  EXPECT_LE(d / 2.0, e * (1 + 1e-9));  // positions / L, L = 2
}

}  // namespace
}  // namespace jb

namespace jb {
namespace {

// The harness path (AnalyticCase::RunExtrapolated): the case's own error measure on the whole
// extrapolated state (ExtrapolateState) falls at order 4 for pure bending's max nodal error,
// and the extrapolated critical load of the Euler column at order 4 as well.
TEST(Extrapolation, CaseRunsMeasureTheExtrapolatedStateAtOrderFour) {
  const auto solver = MakeSolver("newton-rtr");
  SolverOptions o;
  o.tolerance = 1e-13;
  for (const char* name : {"pure-bending-quarter", "cantilever-tip-load-1", "euler-column"}) {
    const auto c = MakeCase(name);
    double e[2], plain[2];
    for (int i = 0; i < 2; ++i) {
      const CaseOutcome x = c->RunExtrapolated(*solver, o, 16 << i);
      ASSERT_TRUE(x.report.converged()) << name << "\n" << x.report.FullReport();
      e[i] = x.error;
      plain[i] = c->Run(*solver, o, 32 << i).error;  // the 2N solve alone
    }
    std::printf("%s: extrapolated %.3g, %.3g (order %.2f); 2N alone %.3g, %.3g\n", name, e[0], e[1],
                std::log2(e[0] / e[1]), plain[0], plain[1]);
    EXPECT_GT(std::log2(e[0] / e[1]), 3.5) << name;
    EXPECT_LT(e[1], 0.05 * plain[1]) << name;
  }
}

}  // namespace
}  // namespace jb

namespace jb {
namespace {

TEST(Extrapolation, RichardsonWeightsAreTheClosedFormsAndCancelTheEvenPowers) {
  const std::vector<double> w2 = RichardsonWeights(2), w3 = RichardsonWeights(3);
  ASSERT_EQ(w2.size(), 2u);
  ASSERT_EQ(w3.size(), 3u);
  EXPECT_NEAR(w2[0], -1.0 / 3, 1e-15);
  EXPECT_NEAR(w2[1], 4.0 / 3, 1e-15);
  EXPECT_NEAR(w3[0], 1.0 / 45, 1e-15);
  EXPECT_NEAR(w3[1], -20.0 / 45, 1e-15);
  EXPECT_NEAR(w3[2], 64.0 / 45, 1e-15);
  // x(h) = 1 + h^2 + h^4 + h^6 at h = 0.1, 0.05, 0.025: three levels leave only the h^6 term,
  // sum_i w_i h_i^6 = h^6 (1 - 20 / 64 + 64 / 4096) / 45 = h^6 / 64.
  auto x = [](double h) { return 1 + h * h + std::pow(h, 4) + std::pow(h, 6); };
  const double h = 0.1;
  const double three = RichardsonCombine({x(h), x(h / 2), x(h / 4)});
  double h6 = 0;
  for (int i = 0; i < 3; ++i) h6 += w3[i] * std::pow(h / (1 << i), 6);
  EXPECT_NEAR(three, 1 + h6, 1e-15);
  EXPECT_NEAR(h6, std::pow(h, 6) / 64, 1e-20);
  EXPECT_THROW(RichardsonWeights(1), std::invalid_argument);
  EXPECT_THROW(RichardsonWeights(4), std::invalid_argument);
}

class ThreeLevels : public ::testing::TestWithParam<const char*> {};

// The case's own error measure on the whole three-level state (AnalyticCase::RunExtrapolated)
// at N = 8 and 16 (finest 32 and 64): order 6; on the tip (SolveExtrapolated), the estimate
// |4 x_4N - 5 x_2N + x_N| / 45 is above the error and below the two-level one's.
TEST_P(ThreeLevels, ReachOrderSixAndTheEstimateBoundsTheError) {
  const auto c = MakeCase(GetParam());
  ASSERT_NE(c, nullptr);
  const auto solver = MakeSolver("newton-rtr");
  SolverOptions o;
  o.tolerance = 1e-13;
  double e[2];
  for (int i = 0; i < 2; ++i) {
    const int n = 8 << i;
    const CaseOutcome x = c->RunExtrapolated(*solver, o, n, 3);
    ASSERT_TRUE(x.report.converged()) << GetParam() << "\n" << x.report.FullReport();
    e[i] = x.error;
    const double two = c->RunExtrapolated(*solver, o, 2 * n, 2).error;  // the same finest mesh
    EXPECT_LT(e[i], 0.05 * two) << GetParam() << " N = " << n;
    if (std::string(GetParam()).rfind("pure-bending", 0) == 0) continue;  // max nodal error
    const Scene scene = c->BuildScene(n);
    const ExtrapolationResult r = SolveExtrapolated(
        scene, {}, *solver, o, [&c](const Problem& p) { return c->InitialGuess(p); }, 3);
    ASSERT_TRUE(r.converged());
    ASSERT_EQ(r.reports.size(), 3u);
    EXPECT_EQ(r.finest_scene.beams[0].elements, 4 * n);
    const Problem finest(r.finest_scene);  // the three-level tip in the 4N state
    VecX xs = r.x_fine();
    const BeamLayout& b = finest.beams().back();
    xs.segment<3>(finest.blocks()[b.PositionBlock(b.elements)].offset) =
        r.beams.back().tip_position;
    const double err = c->Error(finest, xs);
    std::printf("%s N = %d: three-level tip error %.3g, estimate %.3g, two-level %.3g\n",
                GetParam(), n, err, r.error_estimate, two);
    EXPECT_GT(r.error_estimate, err) << GetParam();
    EXPECT_LT(r.error_estimate, 3 * two) << GetParam();
  }
  const double order = std::log2(e[0] / e[1]);
  std::printf("%s: three-level error %.3g (8), %.3g (16), order %.2f\n", GetParam(), e[0], e[1],
              order);
  EXPECT_GT(order, 5.5) << GetParam();
  EXPECT_LT(order, 6.6) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Cases, ThreeLevels,
                         ::testing::Values("pure-bending-72", "elastica-60",
                                           "curved-cantilever-45-600-ks"));

}  // namespace
}  // namespace jb
