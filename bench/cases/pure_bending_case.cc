// SPDX-License-Identifier: MIT
// Pure bending roll-up of a cantilever by a conservative end moment M about a fixed axis:
// n = 0, so the beam is a circle of radius EI/M (Euler's solution), exactly. With the beam
// along x (d1 = z, d2 = -y, d3 = x) and M = M e_z, bending is about d1:
//   r(s) = (sin(k s)/k, (1 - cos(k s))/k, 0),  k = M / EI.
// The midpoint rule's nodes lie on a circle of chords h: an O(h^2) error; the helicoidal
// kinematics reproduces the circle at any N (order 0 here).
#include <cmath>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"

namespace jb {
namespace {

class PureBendingCase : public AnalyticCase {
 public:
  PureBendingCase(std::string name, double turns, Kinematics kin)
      : name_(std::move(name)), turns_(turns), kinematics_(kin) {}
  std::string Name() const override { return name_; }
  std::string Description() const override {
    return "cantilever rolled up by an end moment M = 2 pi t EI/L, t = " + Fmt(turns_) +
           ": circle of radius EI/M";
  }
  // Not the tip alone: for whole turns the midpoint polygon closes exactly on the origin, so the
  // tip error vanishes by symmetry; the nodes show the O(h^2) radius error.
  std::string ErrorMeasure() const override { return "max nodal position error |dr|/L"; }
  double ExpectedOrder() const override { return kinematics_ == Kinematics::kMidpoint ? 2 : 0; }

  Scene BuildScene(int elements) const override {
    Scene s;
    s.name = name_;
    BeamSpec b;
    b.id = "beam";
    b.length = kLength;
    b.elements = elements;
    b.section.EA = b.section.GA1 = b.section.GA2 = 1e4;
    b.section.EI1 = b.section.EI2 = kEI;
    b.section.GJ = 1.0;
    b.rotation = ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ());
    s.beams = {b};
    LoadSpec m;
    m.type = LoadType::kTipMoment;
    m.beam = 0;
    m.value_W = Vec3(0, 0, 2 * M_PI * turns_ * kEI / kLength);
    s.loads = {m};
    s.kinematics = kinematics_;
    return s;
  }

  double Error(const Problem& problem, const VecX& x) const override {
    const double k = 2 * M_PI * turns_ / kLength, h = problem.beams()[0].h;
    const auto frames = NodeFrames(problem, x);
    double e = 0;
    for (size_t n = 0; n < frames[0].size(); ++n) {
      const double s = n * h;
      const Vec3 exact(std::sin(k * s) / k, (1 - std::cos(k * s)) / k, 0);
      e = std::max(e, (frames[0][n].r_W - exact).norm() / kLength);
    }
    return e;
  }

 private:
  static std::string Fmt(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", t);
    return buf;
  }
  static constexpr double kLength = 1.0, kEI = 1.0;
  std::string name_;
  double turns_;
  Kinematics kinematics_;
};

}  // namespace

void AddPureBendingCases(CaseList* cases) {
  cases->push_back(
      std::make_unique<PureBendingCase>("pure-bending-quarter", 0.25, Kinematics::kMidpoint));
  // 72 degrees (t = 0.2): the roll-up of the work-precision race (bench/harness/race.h).
  cases->push_back(
      std::make_unique<PureBendingCase>("pure-bending-72", 0.2, Kinematics::kMidpoint));
  cases->push_back(
      std::make_unique<PureBendingCase>("pure-bending-one-turn", 1.0, Kinematics::kMidpoint));
  cases->push_back(
      std::make_unique<PureBendingCase>("pure-bending-two-turns", 2.0, Kinematics::kMidpoint));
  cases->push_back(std::make_unique<PureBendingCase>("pure-bending-one-turn-helicoidal", 1.0,
                                                     Kinematics::kHelicoidal));
}

}  // namespace jb
