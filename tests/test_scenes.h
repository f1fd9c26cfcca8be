// SPDX-License-Identifier: MIT
// Small scenes built inline for the tests; joints from JointSpec::Pivot, ::Prismatic, ... .
#pragma once

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "bench/cases/case_scenes.h"
#include "models/joints/joint_type.h"
#include "models/problem.h"
#include "models/scene/scene.h"

namespace jb::testing {

// The section and load builders of the case files (bench/cases/case_scenes.h), one copy.
using cases::IsoSection;
using cases::Load;

// A chain of `n_beams` beams of length 1 along x (d1 = z, d2 = -y, d3 = x), clamped.
inline Scene Chain(int n_beams, int elements, const Section& section) {
  Scene s;
  s.name = "test-chain";
  for (int b = 0; b < n_beams; ++b) {
    BeamSpec bs;
    bs.id = "b" + std::to_string(b + 1);
    bs.length = 1.0;
    bs.elements = elements;
    bs.section = section;
    if (b == 0) bs.rotation = FrameFromDirectionNormal(Vec3::UnitX(), Vec3::UnitZ());
    s.beams.push_back(bs);
  }
  s.joints.resize(n_beams - 1);
  return s;
}

// x_ref perturbed on the manifold by a random tangent vector of size `scale`, slides kept
// inside their bounds.
inline VecX RandomConfiguration(const Problem& p, double scale, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  VecX xi(p.tangent_size());
  for (int i = 0; i < xi.size(); ++i) xi[i] = u(gen);
  VecX x;
  Retract(p, p.x_ref(), xi, &x);
  for (const Block& b : p.blocks())
    if (b.kind == BlockKind::kSlide) x[b.offset] = std::clamp(x[b.offset], b.lower, b.upper);
  return x;
}

struct NamedScene {
  std::string name;
  Scene scene;
};
inline void PrintTo(const NamedScene& c, std::ostream* os) { *os << c.name; }

// Two-beam chains with every joint type and law, and a pivot support under an end moment, each
// with `elements` elements per beam and a tip force: the joint-coverage set of the invariant
// tests (tests/models/problem_test.cc and the solver tests).
inline std::vector<NamedScene> JointScenes(int elements) {
  std::vector<NamedScene> cases;
  auto two = [elements](const JointSpec& j) {
    Scene s = Chain(2, elements, IsoSection(1e3, 5e2, 2.0, 1.5));
    s.joints[0] = j;
    s.loads = {Load(LoadType::kTipForce, 1, Vec3(0.3, -1.0, 0.2))};
    return s;
  };
  cases.push_back({"CosinePivot", two(JointSpec::Pivot(0, 2.0, PivotLaw::kCosine))});
  cases.push_back({"LinearPivot", two(JointSpec::Pivot(0, 2.0, PivotLaw::kLinear))});
  cases.push_back({"PrismaticFixed", two(JointSpec::Prismatic(Vec3(1, 0.2, 0), 50, 0.3, false))});
  cases.push_back(
      {"PrismaticConvected", two(JointSpec::Prismatic(Vec3(1, 0, 0.1), 50, 0.3, true))});
  cases.push_back({"Cylindrical",
                   two(JointSpec::Cylindrical(2, 3.0, Vec3(1, 0, 0), 40, 0.2, PivotLaw::kCosine))});
  cases.push_back({"Rigid", two(JointSpec::Rigid())});
  cases.push_back(
      {"Universal", two(MakeJointSpec("universal", {{"axes", std::vector<int>{1, 2}},
                                                    {"kappa", std::vector<double>{2.0, 0.7}},
                                                    {"law", "linear"}}))});
  cases.push_back({"SphericalIsotropic", two(MakeJointSpec("spherical", {{"kappa", 2.0}}))});
  {
    Scene s = two(MakeJointSpec("spherical", {{"kappa", std::vector<double>{2.0, 0.7, 1.3}}}));
    s.beams[1].rotation = Eigen::AngleAxisd(0.5, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    s.loads.push_back(Load(LoadType::kTipMoment, 1, Vec3(0.1, 0.2, -0.3)));
    cases.push_back({"SphericalAnisotropicMoment", s});
  }
  {  // supports as joints to the ground
    Scene s = two(JointSpec::Pivot(0, 2.0, PivotLaw::kLinear));
    s.support.type = SupportType::kJoint;
    s.support.joint = MakeJointSpec("spherical", {{"kappa", std::vector<double>{3.0, 1.0, 2.0}}});
    cases.push_back({"BallSupport", s});
    s.support.joint = MakeJointSpec("universal", {{"axes", std::vector<int>{2, 1}},
                                                  {"kappa", std::vector<double>{3.0, 1.5}},
                                                  {"law", "linear"}});
    cases.push_back({"UniversalSupport", s});
  }
  Scene s = two(JointSpec::Pivot(0, 2.0, PivotLaw::kLinear));
  s.support.type = SupportType::kPivot;
  s.support.axis_W = Vec3(0, 0, -1);  // -d1: a reversed axis
  s.loads.push_back(Load(LoadType::kTipMoment, 1, Vec3(0.4, 0.1, 0)));
  cases.push_back({"PivotSupportMomentLinear", s});
  return cases;
}

// JointScenes(4) and four mixed scenes (three beams with a cylindrical and a convected
// prismatic joint, curvature, distributed loads and an end moment, in both kinematics; a
// curved beam of six elements under an end moment, in both kinematics): every joint, law,
// support, load and kinematics.
inline std::vector<NamedScene> CoverageScenes() {
  std::vector<NamedScene> cases = JointScenes(4);
  const Section sec = IsoSection(1e3, 5e2, 2.0, 1.5);
  {
    Scene s = Chain(3, 3, sec);
    s.joints = {JointSpec::Cylindrical(0, 1.0, Vec3(1, 0, 0), 30, 0.5, PivotLaw::kLinear),
                JointSpec::Prismatic(Vec3(0, 1, 1), 20, 1e300, true)};
    s.beams[1].rotation = Eigen::AngleAxisd(0.4, Vec3::UnitX()).toRotationMatrix();
    s.beams[2].section.curvature0 = Vec3(0.3, -0.2, 0.1);
    s.loads = {Load(LoadType::kDistributedForce, 0, Vec3(0, 0, -0.5)),
               Load(LoadType::kTipForce, 1, Vec3(0.1, 0.2, 0.3)),
               Load(LoadType::kTipMoment, 2, Vec3(0.0, 0.3, 0.5)),
               Load(LoadType::kDistributedForce, 2, Vec3(0.2, 0, 0))};
    cases.push_back({"ThreeBeamsMixed", s});
    s.kinematics = Kinematics::kHelicoidal;
    cases.push_back({"ThreeBeamsMixedHelicoidal", s});
  }
  {
    Scene s = Chain(1, 6, sec);
    s.beams[0].section.curvature0 = Vec3(0.5, 0, 0);
    s.beams[0].section.EI2 = 3.0;
    s.loads = {Load(LoadType::kTipMoment, 0, Vec3(0, 0, 1.0)),
               Load(LoadType::kTipForce, 0, Vec3(0, 1, 0))};
    cases.push_back({"CurvedMoment", s});
    // Helicoidal on six elements: four of them in the lanes of the four-element kernels (the
    // assembly, the chord retraction), two one by one.
    s.kinematics = Kinematics::kHelicoidal;
    cases.push_back({"CurvedMomentHelicoidal", s});
  }
  return cases;
}

// The example scene files of data/scenes, sorted.
inline std::vector<std::string> ExampleScenes() {
  std::vector<std::string> files;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(JB_SOURCE_DIR) + "/data/scenes"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace jb::testing
