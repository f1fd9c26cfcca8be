// SPDX-License-Identifier: MIT
// The 45-degree bend of Bathe & Bolourchi (1979): a cantilever whose reference shape is an arc
// of radius R = 100 and angle pi/4 in the x-y plane, from the clamp at the origin tangent to x
// towards +y (centre (0, R, 0)), under an out-of-plane dead tip force P e_z, P = 300, 450, 600.
// One beam with reference curvature u0 = (1/R, 0, 0) about d1 = z (d2 = -y, d3 = x at the
// clamp; d3' = u0 d1 x d3 = +y / R). Unit square section, E = 1e7, G = E/2:
//   EA = 1e7, GA = 5e6, EI = 1e7/12, GJ = G (1/6) = 5e6/6; the "-ks" case has the shear
// correction k = 5/6, GA = 4.16667e6 (the section of BeamDyn's own curved-beam example).
// No closed form: the exact solution is the shooting reference of the same scene (bending,
// twisting and shear together; tolerance 1e-12). closed_form_cases_test.cc checks it against
// the published tip positions (Simo & Vu-Quoc 1986).
// One load step: every solver converges from the reference arc under the full load, at
// N = 8 ... 1024 for P = 300 and 600 (42-78 iterations, default options; the Solve/bend45 rows
// of bench/micro/solve_benchmark.cc up to N = 4096), so the timings of the suite are those of
// a single solve.
#include <cmath>
#include <cstdio>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

constexpr double kE = 1e7;  // F / L^2 (unit section: EA = E)

class CurvedCantileverCase : public AnalyticCase {
 public:
  // GA: the shear stiffness; "-ks" names the variant with the shear correction k = 5/6.
  CurvedCantileverCase(double P, double GA, std::string suffix)
      : P_(P), GA_(GA), suffix_(std::move(suffix)) {}
  std::string Name() const override {
    return "curved-cantilever-45-" + std::to_string(static_cast<int>(P_)) + suffix_;
  }
  std::string Description() const override {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "45-degree bend (R = 100) under an out-of-plane tip force P = %g (Bathe & "
                  "Bolourchi 1979), GA = %g%s: exact = shooting of the same scene",
                  P_, GA_, suffix_.empty() ? "" : " (k = 5/6, the BeamDyn case of the race)");
    return buf;
  }
  std::string ErrorMeasure() const override {
    return "relative tip position error |dr|/(R pi/4) against the shooting reference";
  }
  int LoadSteps() const override { return kLoadSteps; }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = Name();
    Section section = cases::IsoSection(kE, GA_, kE / 12, kE / 2 / 6);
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
  static constexpr double kRadius = 100.0;  // L
  static constexpr int kLoadSteps = 1;
  // Continuation of the reference (it converges in one step too; three cost < 1 ms).
  static constexpr int kShootingSteps = 3;
  double P_, GA_;
  std::string suffix_;
};

}  // namespace

void AddCurvedCantileverCases(CaseList* cases) {
  for (double P : {300.0, 450.0, 600.0})
    cases->push_back(std::make_unique<CurvedCantileverCase>(P, kE / 2, ""));
  // The case of the work-precision race against BeamDyn (bench/harness/race.h): GA = 5/6 E/2.
  cases->push_back(std::make_unique<CurvedCantileverCase>(600.0, kE / 2 * 5 / 6, "-ks"));
}

}  // namespace jb
