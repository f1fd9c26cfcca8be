// SPDX-License-Identifier: MIT
// The 45-degree bend of Bathe & Bolourchi (1979): a cantilever whose reference shape is an arc
// of radius R = 100 and angle pi/4 in the x-y plane, from the clamp at the origin tangent to x
// towards +y (centre (0, R, 0)), under an out-of-plane dead tip force P e_z, P = 300, 450, 600.
// One beam with reference curvature u0 = (1/R, 0, 0) about d1 = z (d2 = -y, d3 = x at the
// clamp; d3' = u0 d1 x d3 = +y / R). Unit square section, E = 1e7, G = E/2:
//   EA = 1e7, GA = 5e6, EI = 1e7/12, GJ = G (1/6) = 5e6/6.
// No closed form: the exact solution is the shooting reference of the same scene (bending,
// twisting and shear together; tolerance 1e-12). closed_form_cases_test.cc checks it against
// the published tip positions (Simo & Vu-Quoc 1986).
// Ten load steps. Measured at N = 32, P = 600 (iterations summed over the steps): ceres-energy
// converges in one step (42 iterations; 250 in ten), but ceres-equilibrium needs ~2100
// iterations (10 s) from the reference arc with 1 to 6 steps and 54-69 with 8 to 12 steps;
// ten steps are in that window for P = 300, 450 and 600 (56, 59, 61 iterations).
// Residual floor eps (EA / h) L / P = 2.2e-16 * 1e7 * 32 / 300 = 2.3e-10 at N = 32 (measured
// below 1e-10 with ceres-energy; 1.2e-10 to 2.1e-10 at N = 64). It scales with 1/P: the first
// load steps may stop above a 1e-9 tolerance, which is harmless (only the last step counts).
#include <cmath>
#include <cstdio>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

class CurvedCantileverCase : public AnalyticCase {
 public:
  explicit CurvedCantileverCase(double P) : P_(P) {}
  std::string Name() const override {
    return "curved-cantilever-45-" + std::to_string(static_cast<int>(P_));
  }
  std::string Description() const override {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "45-degree bend (R = 100) under an out-of-plane tip force P = %g (Bathe & "
                  "Bolourchi 1979): exact = shooting of the same scene",
                  P_);
    return buf;
  }
  std::string ErrorMeasure() const override {
    return "relative tip position error |dr|/(R pi/4) against the shooting reference";
  }
  int LoadSteps() const override { return kLoadSteps; }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = Name();
    Section section = cases::IsoSection(kE, kE / 2, kE / 12, kE / 2 / 6);
    section.curvature0 = Vec3(1 / kRadius, 0, 0);
    s.beams = {cases::Beam("bend", kRadius * M_PI / 4, elements, section,
                           ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ()))};
    s.loads = {cases::Load(LoadType::kTipForce, 0, Vec3(0, 0, P_))};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    return cases::RelativeTipError(problem, x, 0,
                                   cases::ShootingExact(problem.scene(), kShootingSteps));
  }

 private:
  static constexpr double kRadius = 100.0, kE = 1e7;  // L; F / L^2 (unit section: EA = E)
  static constexpr int kLoadSteps = 10;
  // Continuation of the reference (it converges in one step too; three cost < 1 ms).
  static constexpr int kShootingSteps = 3;
  double P_;
};

}  // namespace

void AddCurvedCantileverCases(CaseList* cases) {
  for (double P : {300.0, 450.0, 600.0})
    cases->push_back(std::make_unique<CurvedCantileverCase>(P));
}

}  // namespace jb
