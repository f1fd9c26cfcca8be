// SPDX-License-Identifier: MIT
// Rounding-zero eigenvalues (solvers/linalg/zero_modes.h). A clamped column of isotropic section
// pushed to 1.6 times its critical load (the extremes suite's stop-none-push: two beams and a
// prismatic joint) buckles; its buckled plane may turn about the load axis at no cost, so the
// tangent at the buckled state has an exact zero eigenvalue. Expected, independently of the
// code: the family Lambda' = Q_a Lambda R_3(-a), r' = Q_a r (Q_a the turn by a about the load
// axis e_x through the clamp, R_3 about the section's own d_3) keeps every strain's length for
// EI_1 = EI_2, GA_1 = GA_2 and does no work against a load along e_x, so its tangent moves each
// node by e_x x r. Checked:
//   * newton-rtr converges at N = 2048 (its trust region collapsed on the mode before, exit 1);
//   * the report: 0 negative and 1 zero eigenvalue, stable;
//   * the zero mode's position part is e_x x r at every node, to 1e-6;
//   * with EI_2 = 2 EI_1 (no symmetry) the same load gives no zero eigenvalue.
#include "solvers/linalg/zero_modes.h"

#include <gtest/gtest.h>

#include "models/scene/scene_reader.h"
#include "solvers/measure/convergence.h"
#include "solvers/methods/newton_rtr.h"
#include "solvers/solver.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

Scene PushedColumn(int elements_per_beam, double ei2_over_ei1) {
  Scene s = ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/extremes/stop-none-push.yaml");
  for (BeamSpec& b : s.beams) {
    b.elements = elements_per_beam;
    b.section.EI2 = ei2_over_ei1 * b.section.EI1;
  }
  return s;
}

TEST(ZeroModes, BuckledIsotropicColumnIsNeutralAboutItsLoadAxis) {
  for (int n : {32, 1024}) {
    const Problem p(PushedColumn(n, 1.0));
    VecX x = p.x_ref();
    const Report r = NewtonRtrSolver().Solve(p, SolverOptions{}, &x);
    ASSERT_TRUE(r.converged()) << n << "\n" << r.FullReport();
    EXPECT_EQ(r.negative_eigenvalues, 0) << n;
    EXPECT_EQ(r.zero_eigenvalues, 1) << n;
    EXPECT_TRUE(r.ToJson()["stable"].get<bool>());

    // The buckled state: the tip has left the axis.
    const ConvergenceMeasure measure(p);
    VecX g;
    SparseMatrix H;
    measure.tangent().Assemble(x, &g, &H);
    StiffnessFactor f(p, measure.tangent().pattern());
    ASSERT_TRUE(f.Factorize(H, ActiveStops(p, x, g)));
    const ZeroModes z = FindZeroModes(f, ZeroTolerance(H, f.scale()));
    ASSERT_EQ(z.count, 1) << n;
    EXPECT_LE(std::abs(z.values[0]), ZeroTolerance(H, f.scale()));
    const VecX mode = f.ToTangent(z.modes.col(0));
    double num = 0, den = 0, lateral = 0;
    for (const Block& b : p.blocks()) {
      if (b.kind != BlockKind::kPosition) continue;
      const Vec3 r_node = x.segment<3>(b.offset);
      const Vec3 t = Vec3::UnitX().cross(r_node);
      num += t.dot(mode.segment<3>(b.tangent_offset));
      den += t.squaredNorm();
      lateral = std::max(lateral, std::hypot(r_node.y(), r_node.z()));
    }
    ASSERT_GT(lateral, 0.1) << n << ": not buckled";
    const double c = num / den;
    double misfit = 0, size = 0;
    for (const Block& b : p.blocks()) {
      if (b.kind != BlockKind::kPosition) continue;
      const Vec3 t = Vec3::UnitX().cross(Vec3(x.segment<3>(b.offset)));
      misfit = std::max(misfit, (mode.segment<3>(b.tangent_offset) - c * t).norm());
      size = std::max(size, (c * t).norm());
    }
    EXPECT_LE(misfit, 1e-6 * size) << n;
  }
}

// A review found the first threshold (1e3 eps max diag) too loose: the bending eigenvalues of
// slender beams fell below it. A straight column (EI_2 = 2 EI_1) at 1.05 P_cr has exactly one
// negative eigenvalue (the weak plane; the strong plane's P_cr is twice as large), at
// EA L^2/EI = 1e8, N = 512 and 1e10, N = 32: ceres-energy stays on the straight path there.
// The slender cantilever scenes have no symmetry: no zero eigenvalue.
TEST(ZeroModes, PhysicalModesOfSlenderBeamsAreNotZero) {
  const Scene column = ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/scenes/euler_column.yaml");
  for (const auto& [EA, n] : {std::pair{1e8, 512}, std::pair{1e10, 32}}) {
    Scene s = column;
    s.beams[0].section.EA = s.beams[0].section.GA1 = s.beams[0].section.GA2 = EA;
    const Problem p(s, {n, 1.05 * M_PI * M_PI / 4, {}});
    VecX x = p.x_ref();
    const Report r = MakeSolver("ceres-energy")->Solve(p, SolverOptions{}, &x);
    ASSERT_TRUE(r.converged()) << EA << " " << n << "\n" << r.FullReport();
    EXPECT_EQ(r.negative_eigenvalues, 1) << EA << " " << n;
    EXPECT_EQ(r.zero_eigenvalues, 0) << EA << " " << n;
  }
  for (const char* f : {"slender-1e08.yaml", "slender-1e10.yaml"}) {
    const Problem p(ReadSceneFile(std::string(JB_SOURCE_DIR) + "/data/extremes/" + f),
                    {1024, 1.0, {}});
    VecX x = p.x_ref();
    const Report r = NewtonRtrSolver().Solve(p, SolverOptions{}, &x);
    ASSERT_TRUE(r.converged()) << f << "\n" << r.FullReport();
    EXPECT_EQ(r.negative_eigenvalues, 0) << f;
    EXPECT_EQ(r.zero_eigenvalues, 0) << f;
  }
}

TEST(ZeroModes, AnisotropicColumnHasNone) {
  const Problem p(PushedColumn(32, 2.0));
  VecX x = p.x_ref();
  const Report r = NewtonRtrSolver().Solve(p, SolverOptions{}, &x);
  ASSERT_TRUE(r.converged()) << r.FullReport();
  EXPECT_EQ(r.negative_eigenvalues, 0);
  EXPECT_EQ(r.zero_eigenvalues, 0);
}

}  // namespace
}  // namespace jb
