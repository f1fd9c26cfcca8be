// SPDX-License-Identifier: MIT
// Two links on a universal (Cardan) joint with two different springs: clamp, links of length
// l1 = l2 = 1 along x (d1 = z, d2 = -y, d3 = x), the joint about d1 and then about d2 turned by
// phi1 (axes [1, 2]), linear springs K1 = 0.8, K2 = 1.5, and a tip force F = (0.2, -0.6, 0.5)
// out of every plane of the chain. The equilibrium of the joint is K1 phi1 = a1 . m_C(0),
// K2 phi2 = a2 . m_C(0), with m_C(0) the moment about the joint of the load beyond it
// (models/joints/universal_joint.cc); for rigid links m_C(0) = l2 d x F and the angles are
// the root of a 2 x 2 system (tests/models/joints/universal_joint_test.cc).
//
// The links are elastic (EI = 10, GJ = 10), so the joint angles converge at the midpoint rule's
// order 2 to the continuum's. The exact angles are the shooting reference
// (bench/cases/reference/shooting.h) of the same scene, which crosses the universal joint
// through its JointModel (its coordinates angle1, angle2 are shooting unknowns).
#include <algorithm>
#include <cmath>
#include <limits>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "bench/cases/case_scenes.h"
#include "models/joints/joint_type.h"

namespace jb {
namespace {

class UniversalTwoSpringsCase : public AnalyticCase {
 public:
  std::string Name() const override { return "universal-two-springs"; }
  std::string Description() const override {
    return "two links on a universal joint (about d1, then d2 turned by phi1) with linear "
           "springs K1 != K2, out-of-plane tip force: K_k phi_k = a_k . m_C; exact = shooting "
           "across the universal joint (EI = 10)";
  }
  std::string ErrorMeasure() const override {
    return "relative joint angle error max_k |phi_k - phi_k,exact| / max_k |phi_k,exact| "
           "against the shooting reference";
  }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = Name();
    s.beams = {
        cases::Beam("b1", 1.0, elements, Links(), ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ())),
        cases::Beam("b2", kL2, elements, Links())};
    s.joints = {MakeJointSpec("universal", {{"axes", std::vector<int>{1, 2}},
                                            {"kappa", std::vector<double>{kK1, kK2}},
                                            {"law", "linear"}})};
    s.loads = {cases::Load(LoadType::kTipForce, 1, Force())};
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    const ShootingResult exact = cases::ShootingExact(problem.scene());
    if (!exact.converged || exact.joint_coordinates.size() != 1 ||
        exact.joint_coordinates[0].size() != 2)
      return std::numeric_limits<double>::infinity();
    const std::vector<double>& phi = exact.joint_coordinates[0];  // angle1, angle2
    const double scale = std::max(std::abs(phi[0]), std::abs(phi[1]));
    double e = 0;
    for (int k = 0; k < 2; ++k)
      e = std::max(e, std::abs(JointCoordinate(problem, x, 0, k) - phi[k]));
    return e / scale;
  }

 private:
  static constexpr double kL2 = 1.0, kK1 = 0.8, kK2 = 1.5, kEI = 10.0, kEA = 1e3;
  static Vec3 Force() { return Vec3(0.2, -0.6, 0.5); }
  static Section Links() { return cases::IsoSection(kEA, kEA, kEI, kEI); }
};

}  // namespace

void AddUniversalTwoSpringsCases(CaseList* cases) {
  cases->push_back(std::make_unique<UniversalTwoSpringsCase>());
}

}  // namespace jb
