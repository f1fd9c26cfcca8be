// SPDX-License-Identifier: MIT
// Euler's elastica beyond buckling: a clamped column under a compressive dead tip load P above
// P_cr, on its buckled branch with tip rotation alpha. For the inextensible, unshearable rod
// (Euler 1744; Timoshenko & Gere §2.7), with k = sin(alpha/2) and K, E the complete elliptic
// integrals of modulus k (GSL gsl_sf_ellint_Kcomp/Ecomp take k, not m = k^2):
//   P = K(k)^2 EI / L^2,  tip along the column x_L = L (2 E(k)/K(k) - 1),  deflection 2 k L / K(k).
// The case's exact solution is the shooting solution of (7) for the same, finite EA and GA
// (bench/cases/reference/shooting.h), started from the elliptic solution, so that the error is
// the discretisation error alone; tests/bench/cases/elastica_case_test.cc checks that shooting
// reproduces the elliptic closed form as EA, GA grow.
// The solve starts from the first mode shape theta(s) = alpha sin(pi s / 2L), which selects the
// branch (the straight column is an unstable equilibrium there).
#include <gsl/gsl_sf_ellint.h>

#include <cmath>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/elastica.h"
#include "bench/cases/reference/shooting.h"

namespace jb {

ElasticaClosedForm EulerElastica(double alpha, double EI, double L) {
  const double k = std::sin(alpha / 2);
  const double K = gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE);
  const double E = gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE);
  return {K * K * EI / (L * L), L * (2 * E / K - 1), 2 * k * L / K};
}

Scene ElasticaScene(double alpha, int elements, double EA, double GA) {
  Scene s;
  s.name = "elastica";
  BeamSpec b;
  b.id = "column";
  b.length = 1.0;
  b.elements = elements;
  b.section.EA = EA;
  b.section.GA1 = b.section.GA2 = GA;
  b.section.EI1 = 1.0;  // about d1 = z: the plane x-y
  b.section.EI2 = 2.0;
  b.section.GJ = 1.0;
  b.rotation = ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ());
  s.beams = {b};
  LoadSpec f;
  f.type = LoadType::kTipForce;
  f.beam = 0;
  f.value_W = Vec3(-EulerElastica(alpha, 1.0, 1.0).P, 0, 0);
  s.loads = {f};
  return s;
}

ShootingResult ElasticaShooting(const Scene& scene, double alpha) {
  const ElasticaClosedForm c = EulerElastica(alpha, 1.0, 1.0);
  ShootingResult guess;
  guess.base_moment_W = Vec3(0, 0, c.P * c.deflection);  // (r(L) - r(0)) x F about z
  return SolveByShooting(scene, ShootingOptions{}, &guess);
}

namespace {

constexpr double kEA = 1e4, kGA = 1e4;

class ElasticaCase : public AnalyticCase {
 public:
  ElasticaCase(std::string name, double alpha) : name_(std::move(name)), alpha_(alpha) {}
  std::string Name() const override { return name_; }
  std::string Description() const override {
    return "elastica of a clamped column beyond buckling, tip rotation " +
           std::to_string(int(std::lround(alpha_ * 180 / M_PI))) +
           " deg: P = K(k)^2 EI/L^2, k = sin(alpha/2)";
  }
  std::string ErrorMeasure() const override { return "relative tip position error |dr|/L"; }
  Scene BuildScene(int elements) const override {
    return ElasticaScene(alpha_, elements, kEA, kGA);
  }

  VecX InitialGuess(const Problem& p) const override {
    VecX x = p.x_ref();
    const BeamLayout& bl = p.beams()[0];
    Vec3 r = Vec3::Zero();
    for (int n = 1; n <= bl.elements; ++n) {
      const double mid = alpha_ * std::sin(M_PI * (n - 0.5) * bl.h / 2);
      const double th = alpha_ * std::sin(M_PI * n * bl.h / 2);
      r += bl.h * Vec3(std::cos(mid), std::sin(mid), 0);
      const Quat q = Quat(Eigen::AngleAxisd(th, Vec3::UnitZ())) * bl.q_ref[n];
      x.segment<3>(p.blocks()[bl.PositionBlock(n)].offset) = r;
      double* qa = x.data() + p.blocks()[bl.QuaternionBlock(n)].offset;
      qa[0] = q.w();
      qa[1] = q.x();
      qa[2] = q.y();
      qa[3] = q.z();
    }
    return x;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    const ShootingResult exact = ElasticaShooting(BuildScene(1), alpha_);
    if (!exact.converged) return std::numeric_limits<double>::quiet_NaN();
    return (TipPosition(problem, x, 0) - exact.beams[0].tip_position_W).norm();
  }

 private:
  std::string name_;
  double alpha_;
};

}  // namespace

void AddElasticaCases(CaseList* cases) {
  for (int deg : {30, 60, 90, 150})
    cases->push_back(
        std::make_unique<ElasticaCase>("elastica-" + std::to_string(deg), deg * M_PI / 180));
}

}  // namespace jb
