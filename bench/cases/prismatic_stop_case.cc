// SPDX-License-Identifier: MIT
// Two beams along x joined by a prismatic joint (30)-(33) with the report's space-fixed axis
// c_1 = e_x, spring hat kappa = 50 and stop B, under an axial dead tip force F e_x. The internal
// force is n = F e_x everywhere (7), the beams stay straight and stretch by F l / EA, and the
// slide carries c_1 . n = hat kappa delta (31) until the stop (33) holds it:
//   delta = min(F / hat kappa, B),   tip x = l1 + l2 + F (l1 + l2) / EA + delta.
// F / hat kappa = 0.02: B = 0.5 leaves the stop inactive, B = 0.01 makes it active. Constant
// strains: exact at any N for either kinematics (order 0).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

class PrismaticStopCase : public AnalyticCase {
 public:
  PrismaticStopCase(std::string name, double bound) : name_(std::move(name)), bound_(bound) {}
  std::string Name() const override { return name_; }
  std::string Description() const override {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "axial tip force on two beams with a prismatic spring, stop B = %g: delta = "
                  "min(F/kappa, B), tip x = l1 + l2 + F (l1 + l2)/EA + delta",
                  bound_);
    return buf;
  }
  std::string ErrorMeasure() const override {
    return "relative tip position error |dr|/L plus slide error |d delta|/L";
  }
  double ExpectedOrder() const override { return 0; }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = name_;
    const Section section = cases::IsoSection(kEA, kEA, kEI, kEI);
    s.beams = {
        cases::Beam("b1", kL1, elements, section, ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ())),
        cases::Beam("b2", kL2, elements, section)};
    s.joints = {JointSpec::Prismatic(Vec3::UnitX(), kKappaSlide, bound_, false)};
    s.loads = {cases::Load(LoadType::kTipForce, 1, Vec3(kForce, 0, 0))};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    const double L = problem.scene().TotalLength();
    const double delta_exact = ExactSlide();
    const Vec3 tip_exact(L + kForce * L / kEA + delta_exact, 0, 0);
    return (TipPosition(problem, x, 1) - tip_exact).norm() / L +
           std::abs(JointCoordinate(problem, x, 0, 0) - delta_exact) / L;
  }

 private:
  double ExactSlide() const { return std::min(kForce / kKappaSlide, bound_); }

  // EA = 100 F keeps the residual floor eps (EA / h) L / F ~ 1e-12 below the 1e-11 tolerance.
  static constexpr double kL1 = 1.0, kL2 = 1.0, kEA = 100.0, kEI = 1.0;
  static constexpr double kKappaSlide = 50.0, kForce = 1.0;
  std::string name_;
  double bound_;
};

}  // namespace

void AddPrismaticStopCases(CaseList* cases) {
  cases->push_back(std::make_unique<PrismaticStopCase>("prismatic-stop-inactive", 0.5));
  cases->push_back(std::make_unique<PrismaticStopCase>("prismatic-stop-active", 0.01));
}

}  // namespace jb
