// SPDX-License-Identifier: MIT
// Two links on a pivot spring: clamp, links of length l1 = l2 = 1 along x (d1 = z, d2 = -y,
// d3 = x), a pivot (13)-(15) about the shared director d1 = z (axis index 0), tip force
// (0, -F, 0) on the second link. For rigid links the moment about the pivot is
// a . m_C(0) = -F l2 cos(phi) (derivation in bench/cases/reference/shooting.cc), so
//   cosine law (25):  kappa sin(phi) = -F l2 cos(phi),  phi = -atan(F l2 / kappa);
//   linear law:       kappa phi      = -F l2 cos(phi),  phi in (-pi/2, 0).
// Nearly rigid links would leave the closed form inexact by O(F l^2 / EI) and push the residual
// floor eps (EA / h) L / F (data/scenes/cylindrical.yaml) above the tolerance; instead the links
// are elastic (EI = 10) and the exact angle is the shooting reference of the same scene, so the
// joint angle converges at the midpoint rule's order 2. closed_form_cases_test.cc checks that
// the shooting angle of this scene with stiff links (1e9) is the closed form above.
#include <cmath>
#include <limits>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

class RigidLinksPivotCase : public AnalyticCase {
 public:
  RigidLinksPivotCase(std::string name, PivotLaw law) : name_(std::move(name)), law_(law) {}
  std::string Name() const override { return name_; }
  std::string Description() const override {
    return law_ == PivotLaw::kCosine
               ? "two links on a cosine-law pivot spring, tip force F: kappa sin(phi) = "
                 "-F l2 cos(phi) for rigid links; exact = shooting of the elastic scene (EI = 10)"
               : "two links on a linear-law pivot spring, tip force F: kappa phi = -F l2 cos(phi) "
                 "for rigid links; exact = shooting of the elastic scene (EI = 10)";
  }
  std::string ErrorMeasure() const override {
    return "relative joint angle error |phi - phi_exact| / |phi_exact| against the shooting "
           "reference";
  }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = name_;
    const Section section = cases::IsoSection(kEA, kEA, kEI, kEI);
    s.beams = {
        cases::Beam("b1", 1.0, elements, section, ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ())),
        cases::Beam("b2", kL2, elements, section)};
    s.joints = {JointSpec::Pivot(0, kKappa, law_)};
    s.loads = {cases::Load(LoadType::kTipForce, 1, Vec3(0, -kForce, 0))};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    const ShootingResult exact = cases::ShootingExact(problem.scene());
    if (!exact.converged) return std::numeric_limits<double>::infinity();
    const double phi_exact = exact.joint_angles[0];
    return std::abs(JointCoordinate(problem, x, 0, 0) - phi_exact) / std::abs(phi_exact);
  }

 private:
  // kappa in F L / rad, F in F: F l2 / kappa = 1, phi = -pi/4 (cosine) or -0.739 (linear) for
  // rigid links.
  static constexpr double kL2 = 1.0, kKappa = 1.0, kForce = 1.0;
  static constexpr double kEI = 10.0, kEA = 1e3;
  std::string name_;
  PivotLaw law_;
};

}  // namespace

void AddRigidLinksPivotCases(CaseList* cases) {
  cases->push_back(
      std::make_unique<RigidLinksPivotCase>("rigid-links-pivot-cosine", PivotLaw::kCosine));
  cases->push_back(
      std::make_unique<RigidLinksPivotCase>("rigid-links-pivot-linear", PivotLaw::kLinear));
}

}  // namespace jb
