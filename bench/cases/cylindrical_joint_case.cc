// SPDX-License-Identifier: MIT
// Two elastic beams along x (d1 = z, d2 = -y, d3 = x) joined by a cylindrical joint (35)-(37):
// a cosine-law pivot (25) about the shared director d1 = z (axis index 0) and a slide along
// c = e_x convected with beam 1's end frame, under a tip force in the x-y plane. The tip force
// transmits no end moment, so the cosine law is a sum of squares and ceres-energy applies
// (models/joints/joint_parts.h). For rigid links the closed form is the pivot's and the
// slide's together (docs/design.md): delta = c . F / hat kappa and
// kappa sin(phi) = l2 (F_y cos(phi) - F_x sin(phi)) with F = (F_x, F_y, 0); with elastic
// links (EI = 10) the exact solution is the shooting reference of the same scene.
#include <cmath>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

class CylindricalJointCase : public AnalyticCase {
 public:
  std::string Name() const override { return "cylindrical-joint"; }
  std::string Description() const override {
    return "two beams on a cylindrical joint (cosine pivot about z, convected slide along x), "
           "tip force in the x-y plane: rigid links give delta = c.F/kappa_s and kappa sin(phi) "
           "= l2 (Fy cos(phi) - Fx sin(phi)); exact = shooting of the elastic scene (EI = 10)";
  }
  std::string ErrorMeasure() const override {
    return "relative tip position error |dr|/L against the shooting reference";
  }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = Name();
    const Section section = cases::IsoSection(kEA, kEA, kEI, kEI);
    s.beams = {
        cases::Beam("b1", 1.0, elements, section, ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ())),
        cases::Beam("b2", 1.0, elements, section)};
    s.joints = {JointSpec::Cylindrical(0, kKappa, Vec3::UnitX(), kKappaSlide, kBound,
                                       PivotLaw::kCosine, /*convected=*/true)};
    s.loads = {cases::Load(LoadType::kTipForce, 1, Vec3(kFx, kFy, 0))};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    return cases::RelativeTipError(problem, x, 1, cases::ShootingExact(problem.scene()));
  }

 private:
  // kappa in F L / rad, hat kappa in F / L, B in L. delta ~ 0.5 / 10 = 0.05 < B: the stop is
  // inactive (prismatic-stop-active covers an active stop).
  static constexpr double kKappa = 1.0, kKappaSlide = 10.0, kBound = 0.5;
  static constexpr double kFx = 0.5, kFy = -1.0, kEI = 10.0, kEA = 1e3;
};

}  // namespace

void AddCylindricalJointCases(CaseList* cases) {
  cases->push_back(std::make_unique<CylindricalJointCase>());
}

}  // namespace jb
