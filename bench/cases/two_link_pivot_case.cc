// SPDX-License-Identifier: MIT
// The example scene data/scenes/two_link_pivot.yaml as a case (the work-precision race of
// bench/harness/race.h): two beams of length 1 along x (EA = GA = 1e4, EI = GJ = 1), clamped,
// on a cosine-law pivot about d1 = z (kappa = 2), a dead tip force (0, -1, 0). No closed form
// for elastic links: the exact solution is the shooting reference of the same scene.
// closed_form_cases_test.cc checks that this scene is the file's.
#include <limits>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

class TwoLinkPivotCase : public AnalyticCase {
 public:
  std::string Name() const override { return "two-link-pivot"; }
  std::string Description() const override {
    return "data/scenes/two_link_pivot.yaml: two links on a cosine pivot spring (kappa = 2) "
           "under a dead tip force; exact = shooting of the same scene";
  }
  std::string ErrorMeasure() const override {
    return "relative tip position error |dr|/L against the shooting reference";
  }
  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = Name();
    const Section section = cases::IsoSection(1e4, 1e4, 1.0, 1.0);
    s.beams = {
        cases::Beam("b1", 1.0, elements, section, ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ())),
        cases::Beam("b2", 1.0, elements, section)};
    s.joints = {JointSpec::Pivot(0, 2.0, PivotLaw::kCosine)};
    s.loads = {cases::Load(LoadType::kTipForce, 1, Vec3(0, -1.0, 0))};
    return s;
  }
  double Error(const Problem& problem, const VecX& x) const override {
    return cases::RelativeTipError(problem, x, 1, cases::ShootingExact(problem.scene()));
  }
};

}  // namespace

void AddTwoLinkPivotCases(CaseList* cases) {
  cases->push_back(std::make_unique<TwoLinkPivotCase>());
}

}  // namespace jb
