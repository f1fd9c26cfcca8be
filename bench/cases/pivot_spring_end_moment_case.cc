// SPDX-License-Identifier: MIT
// An elastic cantilever of two beams joined by a linear-law pivot spring (13)-(15), under a
// conservative end moment M = M e_z on beam 2. Beams along x (d1 = z, d2 = -y, d3 = x), pivot
// about the shared director d1 = z (axis index 0). The internal force vanishes (n = 0, (7)) and
// the moment is M everywhere, so each beam is a circular arc of curvature k = M / EI and the
// joint kinks by phi = M / kappa (a . m_C(0) = kappa phi with a = e_z):
//   beam 1:  r(s) = (sin(k s), 1 - cos(k s), 0) / k,
//   beam 2:  r(s) = r1(l1) + (sin(t0 + k s) - sin t0, cos t0 - cos(t0 + k s), 0) / k,
//            t0 = k l1 + phi.
// The midpoint rule's nodes lie on circles of chords h: an O(h^2) error; the helicoidal
// kinematics reproduces both arcs at any N (order 0). Only the linear law: with a cosine law
// the joint's potential kappa (1 - cos phi) - M phi is not a sum of squares, so ceres-energy
// would not apply (models/joints/joint_parts.h).
#include <algorithm>
#include <cmath>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"

namespace jb {
namespace {

class PivotSpringEndMomentCase : public AnalyticCase {
 public:
  PivotSpringEndMomentCase(std::string name, Kinematics kin)
      : name_(std::move(name)), kinematics_(kin) {}
  std::string Name() const override { return name_; }
  std::string Description() const override {
    return "two beams on a linear pivot spring under an end moment M: arcs of curvature M/EI "
           "and a kink phi = M/kappa at the joint";
  }
  std::string ErrorMeasure() const override { return "max nodal position error |dr|/L"; }
  double ExpectedOrder() const override { return kinematics_ == Kinematics::kMidpoint ? 2 : 0; }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = name_;
    const Section section = cases::IsoSection(kEA, kEA, kEI, kEI);
    s.beams = {
        cases::Beam("b1", kL1, elements, section, ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ())),
        cases::Beam("b2", kL2, elements, section)};
    s.joints = {JointSpec::Pivot(0, kKappa, PivotLaw::kLinear)};
    s.loads = {cases::Load(LoadType::kTipMoment, 1, Vec3(0, 0, kMoment))};
    s.kinematics = kinematics_;
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    const auto frames = NodeFrames(problem, x);
    double e = 0;
    for (int b = 0; b < 2; ++b)
      for (size_t n = 0; n < frames[b].size(); ++n)
        e = std::max(e, (frames[b][n].r_W - Exact(b, n * problem.beams()[b].h)).norm());
    return e / problem.scene().TotalLength();
  }

 private:
  // r(s) of beam b (0 or 1) in closed form (see the top of the file), s in [0, l_b].
  static Vec3 Exact(int b, double s) {
    const double k = kMoment / kEI, t0 = k * kL1 + kMoment / kKappa;
    if (b == 0) return Vec3(std::sin(k * s), 1 - std::cos(k * s), 0) / k;
    const Vec3 r1 = Exact(0, kL1);
    return r1 +
           Vec3(std::sin(t0 + k * s) - std::sin(t0), std::cos(t0) - std::cos(t0 + k * s), 0) / k;
  }

  // k l = pi/4 per beam and phi = pi/8: the tip turns by 5 pi/8. EA = GA = 100 EI/l^2 keeps the
  // residual floor eps (EA / h) L / |M| far below 1e-11 (n = 0: EA does not enter the solution).
  static constexpr double kL1 = 1.0, kL2 = 1.0, kEI = 1.0, kEA = 100.0;
  static constexpr double kMoment = M_PI / 4, kKappa = 2.0;
  std::string name_;
  Kinematics kinematics_;
};

}  // namespace

void AddPivotSpringEndMomentCases(CaseList* cases) {
  cases->push_back(
      std::make_unique<PivotSpringEndMomentCase>("pivot-spring-end-moment", Kinematics::kMidpoint));
  cases->push_back(std::make_unique<PivotSpringEndMomentCase>("pivot-spring-end-moment-helicoidal",
                                                              Kinematics::kHelicoidal));
}

}  // namespace jb
