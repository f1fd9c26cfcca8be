// SPDX-License-Identifier: MIT
// The exact tangent stiffness (models/tangent_model.h) against independent computations, for
// every joint, law, support, load and kinematics (tests/test_scenes.h CoverageScenes):
//   * the analytic gradient equals automatic differentiation of the potential
//     (EnergyModel::Gradient) to rounding;
//   * the Hessian equals central differences of the gradient along the retraction, relative
//     1e-6, at small and at large rotations (both branches of the series in element.h and
//     element_gradient.h);
//   * the Hessian is the second derivative of the energy: J_0(Retract(x, t xi)) fits
//     J_0 + t g.xi + t^2/2 xi.H xi to O(t^3);
//   * each term's Hessian equals forward differentiation of the term's whole gradient
//     (TermHessianAD) to 1e-12 of its largest entry;
//   * the assembly is the sum of its terms one by one (the lanes and the scatter's runs).
#include "models/tangent_model.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "models/energy_model.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

class TangentModelTest : public ::testing::TestWithParam<NamedScene> {};

Eigen::MatrixXd Dense(const SparseMatrix& H) {
  Eigen::MatrixXd L = Eigen::MatrixXd(H);
  Eigen::MatrixXd full = L + L.transpose();
  full.diagonal() = L.diagonal();
  return full;
}

// Central differences of the tangent gradient along the retraction, symmetrised (equal to the
// Hessian of the pull-back: see tangent_model.h).
Eigen::MatrixXd CentralDifferenceHessian(const Problem& p, const TangentModel& m, const VecX& x,
                                         double step) {
  const int n = p.tangent_size();
  Eigen::MatrixXd H(n, n);
  VecX xi = VecX::Zero(n), xp, xm, gp, gm;
  for (int j = 0; j < n; ++j) {
    xi[j] = step;
    Retract(p, x, xi, &xp);
    xi[j] = -step;
    Retract(p, x, xi, &xm);
    xi[j] = 0;
    m.Gradient(xp, &gp);
    m.Gradient(xm, &gm);
    H.col(j) = (gp - gm) / (2 * step);
  }
  return 0.5 * (H + H.transpose());
}

TEST_P(TangentModelTest, GradientEqualsAutomaticDifferentiationOfThePotential) {
  const Problem p(GetParam().scene);
  const EnergyModel energy(p);
  const TangentModel tangent(p);
  for (double scale : {0.05, 0.6}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const VecX x = RandomConfiguration(p, scale, seed);
      VecX g_ad, g;
      const double e_ad = energy.Gradient(x, &g_ad);
      const double e = tangent.Gradient(x, &g);
      EXPECT_NEAR(e, e_ad, 1e-11 * (1 + std::abs(e_ad)));
      EXPECT_LE((g - g_ad).norm(), 1e-10 * (1 + g_ad.norm())) << "scale " << scale;
    }
  }
}

// The energy-only pass (no per-term cost objects) and the energy model take one route to J_0
// (ChainPotential): the same numbers, bit for bit.
TEST_P(TangentModelTest, EnergyIsTheEnergyModelsBitForBit) {
  const Problem p(GetParam().scene);
  const EnergyModel energy(p);
  const TangentModel tangent(p);
  EXPECT_EQ(tangent.Energy(p.x_ref()), 0.0);
  for (double scale : {0.05, 0.6}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const VecX x = RandomConfiguration(p, scale, seed);
      EXPECT_EQ(tangent.Energy(x), energy.Energy(x)) << "scale " << scale;
      VecX g;
      EXPECT_NEAR(tangent.Energy(x), tangent.Gradient(x, &g),
                  1e-11 * (1 + std::abs(energy.Energy(x))));
    }
  }
  EXPECT_EQ(tangent.num_energy_evaluations, 1 + 2 * 2 * 3);
}

TEST_P(TangentModelTest, HessianMatchesCentralDifferences) {
  const Problem p(GetParam().scene);
  const TangentModel tangent(p);
  for (double scale : {0.05, 0.6}) {
    for (unsigned seed = 4; seed <= 5; ++seed) {
      const VecX x = RandomConfiguration(p, scale, seed);
      VecX g;
      SparseMatrix H;
      tangent.Assemble(x, &g, &H);
      const Eigen::MatrixXd Hd = Dense(H);
      const Eigen::MatrixXd Hfd = CentralDifferenceHessian(p, tangent, x, 1e-6);
      EXPECT_LE((Hd - Hfd).norm(), 1e-6 * Hfd.norm()) << "scale " << scale << " seed " << seed;
      VecX g2;
      tangent.Gradient(x, &g2);
      EXPECT_LE((g - g2).norm(), 1e-12 * (1 + g2.norm()));
    }
  }
}

TEST_P(TangentModelTest, HessianIsTheSecondOrderTermOfTheEnergyAlongTheRetraction) {
  const Problem p(GetParam().scene);
  const TangentModel tangent(p);
  const VecX x = RandomConfiguration(p, 0.3, 11);
  VecX g;
  SparseMatrix H;
  const double e0 = tangent.Assemble(x, &g, &H);
  VecX xi(p.tangent_size());
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < xi.size(); ++i) xi[i] = u(gen);
  const double quad = xi.dot(H.selfadjointView<Eigen::Lower>() * xi);
  // The remainder of the second-order model falls like t^3: its ratio at t and t/2 is ~8.
  VecX g0;
  tangent.Gradient(x, &g0);
  double previous = 0;
  for (double t : {1e-2, 5e-3, 2.5e-3}) {
    VecX xt;
    Retract(p, x, t * xi, &xt);
    VecX unused;
    const double et = tangent.Gradient(xt, &unused);
    const double r = std::abs(et - e0 - t * g0.dot(xi) - 0.5 * t * t * quad);
    if (previous > 0) EXPECT_GT(previous / r, 5.0) << "t " << t;
    previous = r;
  }
}

// Every element's Hessian (the closed forms, the first elements chained through their support's
// or joint's frame) against one level of forward differentiation of the term's whole gradient,
// to 1e-12 of the largest entry; small and large rotations. (A joint's or the support's own term
// is forward differentiation on both sides: not compared.)
TEST_P(TangentModelTest, TermHessianEqualsForwardDifferentiationOfTheTermGradient) {
  const Problem p(GetParam().scene);
  int chained = 0;
  for (double scale : {0.05, 0.6, 1.5}) {
    for (unsigned seed = 6; seed <= 8; ++seed) {
      const VecX x = RandomConfiguration(p, scale, seed);
      for (const Term& t : p.terms()) {
        if (t.kind != TermKind::kElement) continue;
        const int K = TermTangentSize(p, t);
        std::vector<double> g(K), H(K * K), g_ad(K), H_ad(K * K);
        const double e = TermHessian(p, t, x, g.data(), H.data());
        const double e_ad = TermHessianAD(p, t, x, g_ad.data(), H_ad.data());
        EXPECT_NEAR(e, e_ad, 1e-13 * (1 + std::abs(e_ad)));
        double dh = 0, hmax = 0, dg = 0, gmax = 0;
        for (int i = 0; i < K * K; ++i) {
          dh = std::max(dh, std::abs(H[i] - H_ad[i]));
          hmax = std::max(hmax, std::abs(H_ad[i]));
        }
        for (int i = 0; i < K; ++i) {
          dg = std::max(dg, std::abs(g[i] - g_ad[i]));
          gmax = std::max(gmax, std::abs(g_ad[i]));
        }
        EXPECT_LE(dh, 1e-12 * hmax) << "term of beam " << t.beam << ", element " << t.element
                                    << ", scale " << scale << ", seed " << seed;
        EXPECT_LE(dg, 1e-13 * (1 + gmax));
        chained += t.kind == TermKind::kElement && t.element == 0;
      }
    }
  }
  EXPECT_GT(chained, 0);
}

// The assembly (four interior elements at once in the lanes of models/lanes.h where they can,
// the scatter's contiguous runs) is the sum of its terms' TermHessian and TermGradient, each
// exactly symmetric, scattered one entry at a time: to 1e-13 of the largest entry.
TEST_P(TangentModelTest, AssembleIsTheSumOfItsTermsOneByOne) {
  const Problem p(GetParam().scene);
  const TangentModel model(p);
  const int n = p.tangent_size();
  for (double scale : {0.05, 1.5}) {
    const VecX x = RandomConfiguration(p, scale, 9);
    VecX g;
    SparseMatrix H;
    model.Assemble(x, &g, &H);
    Eigen::MatrixXd H_ref = Eigen::MatrixXd::Zero(n, n);
    VecX g_ref = VecX::Zero(n);
    for (const Term& t : p.terms()) {
      std::vector<int> index;
      for (int b : t.blocks)
        for (int k = 0; k < p.blocks()[b].tangent_size; ++k)
          index.push_back(p.blocks()[b].tangent_offset + k);
      const int K = static_cast<int>(index.size());
      std::vector<double> gt(K), Ht(K * K);
      TermHessian(p, t, x, gt.data(), Ht.data());
      for (int a = 0; a < K; ++a) {
        g_ref[index[a]] += gt[a];
        for (int b = 0; b < K; ++b) {
          ASSERT_EQ(Ht[a * K + b], Ht[b * K + a]) << "term of beam " << t.beam;
          H_ref(index[a], index[b]) += Ht[a * K + b];
        }
      }
    }
    const Eigen::MatrixXd full = Dense(H);
    EXPECT_LE((full - H_ref).cwiseAbs().maxCoeff(), 1e-13 * H_ref.cwiseAbs().maxCoeff());
    EXPECT_LE((g - g_ref).cwiseAbs().maxCoeff(), 1e-13 * (1 + g_ref.cwiseAbs().maxCoeff()));
  }
}

INSTANTIATE_TEST_SUITE_P(AllJointsSupportsLoads, TangentModelTest,
                         ::testing::ValuesIn(CoverageScenes()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace jb
