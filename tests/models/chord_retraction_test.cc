// SPDX-License-Identifier: MIT
// The chord-rotating retraction (models/chord_retraction.h), for every joint, law, support,
// load and kinematics (tests/test_scenes.h CoverageScenes), against independent computations:
//   * it is a retraction: R(x, 0) = x, and J_0(R(x, t xi)) has the derivative g.xi at t = 0
//     (central differences, relative 1e-7);
//   * along a rigid turn of the chain (on a pivot support) plus any position increments, the
//     tangent model's Hessian plus AddCurvature is the second-order term of J_0(R(x, t xi)):
//     the remainder falls like t^3 (ratio ~8 per halving), on chains without a convected slide
//     (the term left out, see the header);
//   * a rigid turn by 1.3 rad moves every node to exp(omega) r and leaves the elements' energy.
#include "models/chord_retraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "models/rotation.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

class ChordRetractionTest : public ::testing::TestWithParam<NamedScene> {};

VecX RandomTangent(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  VecX xi(n);
  for (int i = 0; i < n; ++i) xi[i] = u(gen);
  return xi;
}

TEST_P(ChordRetractionTest, IsARetractionWithTheSameFirstDerivative) {
  const Problem p(GetParam().scene);
  const TangentModel tangent(p);
  const ChordRetraction chord(p, tangent.pattern());
  const VecX x = RandomConfiguration(p, 0.4, 3);
  VecX x0;
  chord.Retract(x, VecX::Zero(p.tangent_size()), &x0);
  EXPECT_LE((x0 - x).lpNorm<Eigen::Infinity>(), 1e-15 * (1 + x.lpNorm<Eigen::Infinity>()));
  const VecX xi = RandomTangent(p.tangent_size(), 5);
  VecX g, xp, xm, unused;
  tangent.Gradient(x, &g);
  const double t = 1e-5;
  chord.Retract(x, t * xi, &xp);
  chord.Retract(x, -t * xi, &xm);
  const double d = (tangent.Gradient(xp, &unused) - tangent.Gradient(xm, &unused)) / (2 * t);
  EXPECT_NEAR(d, g.dot(xi), 1e-7 * (1 + std::abs(g.dot(xi))));
}

// The same scene on a pivot support about d1 = z (the chains of CoverageScenes run along x with
// d1 = z), and the tangent vector of a rigid rotation of the whole chain about that axis by
// theta: phi_0 = theta, omega = theta z at every node, dr = omega x r, joint coordinates fixed.
Scene OnPivotSupport(Scene s) {
  s.support.type = SupportType::kPivot;
  s.support.axis_W = Vec3(0, 0, 1);
  return s;
}

// x with every slide at 0: a space-fixed slide axis does not turn with the chain, so only then
// is the turn rigid; and the convected slide's left-out term, delta omega x (omega x R c),
// vanishes.
VecX SlidesAtZero(const Problem& p, VecX x) {
  for (const Block& b : p.blocks())
    if (b.kind == BlockKind::kSlide) x[b.offset] = 0;
  return x;
}

VecX RigidTurn(const Problem& p, const VecX& x, double theta) {
  VecX xi = VecX::Zero(p.tangent_size());
  xi[p.blocks()[p.support().block].tangent_offset] = theta;
  const Vec3 omega = theta * Vec3::UnitZ();
  const auto frames = NodeFrames(p, x);
  for (size_t b = 0; b < p.beams().size(); ++b) {
    const BeamLayout& bl = p.beams()[b];
    for (int n = 1; n <= bl.elements; ++n) {
      xi.segment<3>(p.blocks()[bl.PositionBlock(n)].tangent_offset) = omega.cross(frames[b][n].r_W);
      xi.segment<3>(p.blocks()[bl.QuaternionBlock(n)].tangent_offset) = omega;
    }
  }
  return xi;
}

// AddCurvature is the second derivative of the positions where every chord turns with both its
// end frames (it is then w x (w x c)): along a rigid turn plus any position increments. Without
// it the remainder falls like t^2 (checked: the ratio is 4).
TEST_P(ChordRetractionTest, CurvatureMakesTheQuadraticModelExactAlongRigidTurns) {
  const Problem p(OnPivotSupport(GetParam().scene));
  const TangentModel tangent(p);
  const ChordRetraction chord(p, tangent.pattern());
  const VecX x = SlidesAtZero(p, RandomConfiguration(p, 0.3, 11));
  VecX g;
  SparseMatrix H;
  const double e0 = tangent.Assemble(x, &g, &H);
  chord.AddCurvature(x, g, &H);
  VecX xi = RigidTurn(p, x, 1.0);
  const VecX noise = RandomTangent(p.tangent_size(), 13);
  for (const Block& b : p.blocks())
    if (b.kind == BlockKind::kPosition)
      xi.segment<3>(b.tangent_offset) += noise.segment<3>(b.tangent_offset);
  const double quad = xi.dot(H.selfadjointView<Eigen::Lower>() * xi);
  double previous = 0;
  for (double t : {1e-2, 5e-3, 2.5e-3}) {
    VecX xt, unused;
    chord.Retract(x, t * xi, &xt);
    const double r =
        std::abs(tangent.Gradient(xt, &unused) - e0 - t * g.dot(xi) - 0.5 * t * t * quad);
    if (previous > 0) {
      EXPECT_GT(previous / r, 6.0) << "t " << t;
    }
    previous = r;
  }
}

// A rigid turn moves every node to exp(omega) r, however far: no chord is stretched or sheared,
// and the strain energy of the elements (no loads) does not change.
TEST_P(ChordRetractionTest, RigidTurnIsExact) {
  Scene unloaded = OnPivotSupport(GetParam().scene);
  unloaded.loads.clear();
  const Problem p(unloaded);
  const TangentModel tangent(p);
  const ChordRetraction chord(p, tangent.pattern());
  const VecX x = SlidesAtZero(p, RandomConfiguration(p, 0.3, 17));
  const double theta = 1.3;
  VecX y;
  chord.Retract(x, RigidTurn(p, x, theta), &y);
  const Vec3 omega = theta * Vec3::UnitZ();
  double q[4];
  QuatExp(omega.data(), q);
  const auto before = NodeFrames(p, x), after = NodeFrames(p, y);
  for (size_t b = 0; b < p.beams().size(); ++b)
    for (size_t n = 0; n < after[b].size(); ++n) {
      double r[3];
      QuatRotate(q, before[b][n].r_W.data(), r);
      EXPECT_LE((after[b][n].r_W - Vec3(r[0], r[1], r[2])).norm(), 1e-13) << b << " " << n;
    }
  double before_elements = 0, after_elements = 0;
  for (const Term& t : p.terms()) {
    if (t.kind != TermKind::kElement) continue;
    double gt[16];  // an element term has 12 or fewer tangent coordinates
    before_elements += TermGradient(p, t, x, gt);
    after_elements += TermGradient(p, t, y, gt);
  }
  EXPECT_NEAR(after_elements, before_elements, 1e-12 * (1 + std::abs(before_elements)));
}

// On a pattern whose columns are not one run each (the tangent pattern plus the last row in
// every column), AddCurvature finds its slots entry by entry: the same values as on the tangent
// pattern's column runs (the rigid-turn test above checks those), exactly, and nothing added
// to the extra entries.
TEST_P(ChordRetractionTest, CurvatureIsTheSameOnAPatternWithoutColumnRuns) {
  const Problem p(GetParam().scene);
  const TangentModel tangent(p);
  const int n = p.tangent_size();
  const PatternView tight = tangent.pattern();
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < n; ++j) {
    for (int k = tight.outer[j]; k < tight.outer[j + 1]; ++k)
      t.emplace_back(tight.inner[k], j, 0.0);
    if (tight.inner[tight.outer[j + 1] - 1] != n - 1) t.emplace_back(n - 1, j, 0.0);
  }
  SparseMatrix wide(n, n);
  wide.setFromTriplets(t.begin(), t.end());
  wide.makeCompressed();
  const VecX x = RandomConfiguration(p, 0.3, 23);
  VecX g;
  SparseMatrix H;
  tangent.Assemble(x, &g, &H);
  SparseMatrix C = H;  // the curvature alone, on each pattern
  std::fill(C.valuePtr(), C.valuePtr() + C.nonZeros(), 0.0);
  ChordRetraction(p, tangent.pattern()).AddCurvature(x, g, &C);
  ChordRetraction(p, wide).AddCurvature(x, g, &wide);
  ASSERT_GT(C.norm(), 0);
  const Eigen::MatrixXd a(C), b(wide);
  EXPECT_EQ((a - b).lpNorm<Eigen::Infinity>(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(AllJointsSupportsLoads, ChordRetractionTest,
                         ::testing::ValuesIn(CoverageScenes()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace jb
