// SPDX-License-Identifier: MIT
// Every analytic case with every solver, at two meshes: the error bound and the observed order
// of convergence, within [1.8, 2.3] for the midpoint rule; an exact-at-any-N case is asserted
// below 1e-10 instead. Each case must apply to each solver (a case the solver calls invalid
// input fails).
#include <gtest/gtest.h>

#include <cmath>

#include "bench/cases/analytic_case.h"
#include "solvers/solver.h"

namespace jb {
namespace {

struct Param {
  std::string case_name, solver;
};

std::vector<Param> Params() {
  std::vector<Param> p;
  for (const auto& c : CaseNames())
    for (const auto& s : SolverNames()) p.push_back({c, s});
  return p;
}

class AnalyticCaseTest : public ::testing::TestWithParam<Param> {};

TEST_P(AnalyticCaseTest, ErrorAndObservedOrder) {
  const auto c = MakeCase(GetParam().case_name);
  const auto solver = MakeSolver(GetParam().solver);
  SolverOptions o;
  // Exact cases need a residual well below their 1e-10 error bound.
  // The other cases need the state within 1e-8 of equilibrium (solvers/measure/convergence.h), far
  // below their discretisation errors (> 1e-5 at N = 32).
  o.tolerance = c->ExpectedOrder() == 0 ? 1e-11 : 1e-8;
  // Every solver with its own default caps, at N = 16 and 32.
  const int meshes[2] = {16, 32};
  double err[2];
  for (int i = 0; i < 2; ++i) {
    const CaseOutcome out = c->Run(*solver, o, meshes[i]);
    // Every case applies to every solver: invalid input here is a failure, not a skip.
    ASSERT_TRUE(out.applicable) << "invalid input: " << out.report.message;
    ASSERT_TRUE(out.report.converged()) << out.report.FullReport();
    err[i] = out.error;
    std::printf("[%s %s N=%d] error %.3e, %d iterations\n", c->Name().c_str(),
                solver->Name().c_str(), meshes[i], err[i], out.report.iterations);
  }
  if (c->ExpectedOrder() == 0) {
    EXPECT_LT(err[0], 1e-10);
    EXPECT_LT(err[1], 1e-10);
    return;
  }
  const double order = std::log2(err[0] / err[1]);
  EXPECT_GE(order, c->ExpectedOrder() - 0.2);
  EXPECT_LE(order, c->ExpectedOrder() + 0.3);
  EXPECT_LT(err[1], 1e-2);
}

INSTANTIATE_TEST_SUITE_P(AllCasesAllSolvers, AnalyticCaseTest, ::testing::ValuesIn(Params()),
                         [](const auto& info) {
                           std::string n = info.param.case_name + "_" + info.param.solver;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace jb
