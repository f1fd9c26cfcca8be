// SPDX-License-Identifier: MIT
// Large deflection of a cantilever under a transverse dead tip load P (Bisshopp & Drucker 1945),
// alpha = P l^2 / EI = 1 and 5. Beam along x (d1 = z, d2 = -y, d3 = x), P = -P e_y: a planar
// elastica bent about d1, closed form in elliptic integrals (bench/cases/elliptic.h).
//
// Exact solution: the shooting reference (bench/cases/reference/shooting.h) of the SAME scene,
// EA = GA = 1e4, not the inextensible closed form. The closed form needs EA, GA >~ 1e7 P to hold
// to 1e-7, but the attainable equilibrium residual is about eps (EA / h) L / P
// (data/scenes/cylindrical.yaml), 6e-8 at N = 32 for EA = 1e7 P: above the 1e-9 tolerance of the
// tests. With the finite stiffness in both, the error is pure discretisation; the closed form
// is checked against the shooting of this scene to O(P / EA) in closed_form_cases_test.cc.
// One load step: ceres-energy and ceres-equilibrium both converge from the straight beam at
// alpha = 5 (measured: 21 and 530 iterations at N = 32; two steps cost more).
#include <cmath>
#include <cstdio>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

class CantileverTipLoadCase : public AnalyticCase {
 public:
  CantileverTipLoadCase(std::string name, double alpha) : name_(std::move(name)), alpha_(alpha) {}
  std::string Name() const override { return name_; }
  std::string Description() const override {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "cantilever under a transverse dead tip load, P l^2/EI = %g: Bisshopp-Drucker "
                  "elastica (elliptic integrals); exact = shooting of the same scene, EA = GA = "
                  "%g EI/l^2",
                  alpha_, kEA);
    return buf;
  }
  std::string ErrorMeasure() const override {
    return "relative tip position error |dr|/L against the shooting reference";
  }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = name_;
    s.beams = {cases::Beam("beam", kLength, elements, cases::IsoSection(kEA, kEA, kEI, kEI),
                           ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ()))};
    const double P = alpha_ * kEI / (kLength * kLength);
    s.loads = {cases::Load(LoadType::kTipForce, 0, Vec3(0, -P, 0))};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    return cases::RelativeTipError(problem, x, 0, cases::ShootingExact(problem.scene()));
  }

 private:
  static constexpr double kLength = 1.0, kEI = 1.0, kEA = 1e4;
  std::string name_;
  double alpha_;
};

}  // namespace

void AddCantileverTipLoadCases(CaseList* cases) {
  cases->push_back(std::make_unique<CantileverTipLoadCase>("cantilever-tip-load-1", 1.0));
  cases->push_back(std::make_unique<CantileverTipLoadCase>("cantilever-tip-load-5", 5.0));
}

}  // namespace jb
