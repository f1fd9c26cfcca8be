// SPDX-License-Identifier: MIT
// One parameterised suite over every joint type, built from the type's description alone: its
// keys give an example joint (ExampleValues below), so a new type is covered with no change
// here. It runs on the built-ins (JointTypeNames()), on a type the test binary registers outside
// models/ (tests/support/screw_joint.h) and on the example plug-in (examples/joint-plugin,
// loaded with LoadPlugin); those two are registered by the fixture, in the tests' processes only.
//   * scene round trip: the example written as a scene mapping reads back to the spec built in
//     code; each number key below its range is an error `FILE:LINE: key 'joints[0].KEY'`;
//   * the analytic tangent gradient of a two-beam chain against central differences of the
//     energy along the retraction, and the exact tangent against central differences of the
//     gradient (random states, an oblique tip force and an end moment);
//   * the retraction of each of the joint's blocks: identity at 0, first order = the tangent,
//     unit quaternions stay unit;
//   * the outputs: the solve JSON's joints[0] carries the type, the draw kind of the type and
//     every named state value of the model; the VTK shape has the joint's vertex cell;
//   * every solver with its default options on the example chain (3D, an oblique tip force) at 8
//   and 16 elements per beam against the shooting reference (an ODE
//     integration crossing the joint through its model, bench/cases/reference/shooting.h): the
//     beams' tips and the joint's coordinates converge at order 2. A solver that needs a form
//     the joint does not have (ceres-energy and a potential with no sum-of-squares form) must
//     refuse with the joint's reason.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_scenes.h"
#include "bench/harness/solution_json.h"
#include "bench/harness/vtk_output.h"
#include "bench/verify/manufactured.h"
#include "models/energy_model.h"
#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/plugin.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "models/tangent_model.h"
#include "models/terms.h"
#include "solvers/solver.h"
#include "tests/support/screw_joint.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

// A value for each key from its kind and range: numbers 1.5 above their minimum (so a spring
// is stiff enough and a bound leaves room; an optional one without a minimum: its default),
// director 1, a unit vector off every axis, the first choice, pairs (1, 2). Optional keys keep
// their default except numbers.
std::vector<std::pair<std::string, JointValue>> ExampleValues(const JointType& type) {
  std::vector<std::pair<std::string, JointValue>> v;
  for (const JointKey& k : type.keys) {
    const double number = std::isfinite(k.min) ? k.min + 1.5 : 1.5;
    switch (k.kind) {
      case KeyKind::kNumber:
        // An optional number without a lower bound keeps its default (the screw's pitch: 1.5 L
        // per radian would make its chain buckle under the manufactured tension).
        if (!std::isfinite(k.min) && !k.required)
          v.emplace_back(k.name, k.default_value);
        else
          v.emplace_back(k.name, number);
        break;
      case KeyKind::kDirector:
        v.emplace_back(k.name, 1);
        break;
      case KeyKind::kUnitVector:
        v.emplace_back(k.name, Vec3(1, 0.2, 0.1));
        break;
      case KeyKind::kChoice:
      case KeyKind::kChoices:
      case KeyKind::kBool:
        if (k.required) v.emplace_back(k.name, k.default_value);
        break;
      case KeyKind::kNumbers: {
        std::vector<double> xs;
        for (int i = 0; i < k.size; ++i) xs.push_back(number + 0.4 * i);
        v.emplace_back(k.name, xs);
        break;
      }
      case KeyKind::kDirectorPair:
        v.emplace_back(k.name, std::vector<int>{1, 2});
        break;
    }
  }
  return v;
}

// Two beams and the example joint under an oblique tip force and, with `moment`, an end moment
// (the scene's conservative moment about a fixed axis; the shooting reference's moments are dead,
// the same only in a plane, so the order test has none).
Scene ExampleChain(const JointType& type, int elements, bool moment = true) {
  Scene s = Chain(2, elements, IsoSection(1e3, 5e2, 2.0, 1.5));
  s.joints[0] = MakeJointSpec(type.name, ExampleValues(type));
  s.loads = {Load(LoadType::kTipForce, 1, Vec3(0.3, -1.0, 0.5))};
  if (moment) s.loads.push_back(Load(LoadType::kTipMoment, 1, Vec3(0.1, 0.2, -0.3)));
  return s;
}

std::string SceneText(const std::string& joint) {
  return "name: t\nbeams:\n"
         "  - {id: a, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
         "  - {id: b, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
         "joints:\n  - " +
         joint + "\n";
}

std::string Mapping(const std::string& type,
                    const std::vector<std::pair<std::string, JointValue>>& values) {
  std::string m = "{type: " + type;
  for (const auto& [key, value] : values) m += ", " + key + ": " + JointValueText(value);
  return m + "}";
}

class EveryJointType : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == kScrewJointType) RegisterScrewJoint();
    if (GetParam() == "cubic-pivot") LoadPlugin(JB_CUBIC_PIVOT);
    ASSERT_NE(FindJointType(GetParam()), nullptr) << GetParam();
  }
  const JointType& type() const { return *FindJointType(GetParam()); }
};

TEST_P(EveryJointType, SceneRoundTripAndRangeMessages) {
  const auto values = ExampleValues(type());
  const Scene s = ReadSceneString(SceneText(Mapping(type().name, values)), "e.yaml");
  ASSERT_EQ(s.joints.size(), 1u);
  EXPECT_EQ(s.joints[0].type, type().name);
  EXPECT_EQ(s.joints[0].values, MakeJointSpec(type().name, values).values);
  for (const JointKey& k : type().keys) {
    if (k.kind != KeyKind::kNumber || !std::isfinite(k.min)) continue;
    auto bad = values;
    for (auto& [key, value] : bad)
      if (key == k.name) value = k.min - 1;
    try {
      ReadSceneString(SceneText(Mapping(type().name, bad)), "e.yaml");
      ADD_FAILURE() << "no error for " << k.name << " = " << k.min - 1;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "joints[0]." + k.name) << e.what();
      EXPECT_EQ(e.line(), 6) << e.what();
      EXPECT_NE(std::string(e.what()).find("e.yaml:6:"), std::string::npos) << e.what();
    }
  }
}

TEST_P(EveryJointType, TangentGradientAndStiffnessMatchCentralDifferences) {
  const Problem p(ExampleChain(type(), 3));
  const EnergyModel energy(p);
  const TangentModel tangent(p);
  const int n = p.tangent_size();
  for (unsigned seed = 1; seed <= 2; ++seed) {
    const VecX x = RandomConfiguration(p, 0.5, seed);
    VecX g, g_ad, gp, gm;
    tangent.Gradient(x, &g);
    energy.Gradient(x, &g_ad);
    EXPECT_LE((g - g_ad).norm(), 1e-10 * (1 + g_ad.norm()));
    // Energy along the retraction.
    const double h = 1e-6;
    VecX xi = VecX::Zero(n), xp, xm, g_fd(n);
    for (int j = 0; j < n; ++j) {
      xi[j] = h;
      Retract(p, x, xi, &xp);
      xi[j] = -h;
      Retract(p, x, xi, &xm);
      xi[j] = 0;
      g_fd[j] = (energy.Energy(xp) - energy.Energy(xm)) / (2 * h);
    }
    EXPECT_LE((g - g_fd).lpNorm<Eigen::Infinity>(), 1e-6 * (1 + g.lpNorm<Eigen::Infinity>()))
        << "seed " << seed;
    // The exact tangent against differences of the gradient (symmetrised: the retraction's
    // second-order term is antisymmetric away from equilibrium).
    SparseMatrix H;
    tangent.Assemble(x, &g, &H);
    Eigen::MatrixXd L = Eigen::MatrixXd(H), Hd = L + L.transpose();
    Hd.diagonal() = L.diagonal();
    Eigen::MatrixXd Hfd(n, n);
    for (int j = 0; j < n; ++j) {
      xi[j] = h;
      Retract(p, x, xi, &xp);
      xi[j] = -h;
      Retract(p, x, xi, &xm);
      xi[j] = 0;
      tangent.Gradient(xp, &gp);
      tangent.Gradient(xm, &gm);
      Hfd.col(j) = (gp - gm) / (2 * h);
    }
    const Eigen::MatrixXd Hsym = 0.5 * (Hfd + Hfd.transpose());
    EXPECT_LE((Hd - Hsym).norm(), 1e-6 * Hsym.norm()) << "seed " << seed;
  }
}

TEST_P(EveryJointType, RetractionOfEachBlock) {
  const Problem p(ExampleChain(type(), 2));
  const VecX x = RandomConfiguration(p, 0.5, 7);
  VecX same;
  Retract(p, x, VecX::Zero(p.tangent_size()), &same);
  for (int blk : p.joint_layout(0).coord_blocks) {
    const Block& b = p.blocks()[blk];
    EXPECT_LE((same.segment(b.offset, b.size) - x.segment(b.offset, b.size)).norm(), 1e-15);
    for (int c = 0; c < b.tangent_size; ++c) {
      const double t = 1e-6;
      VecX xi = VecX::Zero(p.tangent_size()), xp, xm;
      xi[b.tangent_offset + c] = t;
      Retract(p, x, xi, &xp);
      xi[b.tangent_offset + c] = -t;
      Retract(p, x, xi, &xm);
      const VecX dx = (xp - xm).segment(b.offset, b.size) / (2 * t);
      if (b.kind == BlockKind::kQuaternion) {
        EXPECT_NEAR(xp.segment(b.offset, 4).norm(), 1.0, 1e-15);
        // d/dt exp(t e_c) q = [0, e_c / 2] q.
        double w[4] = {0, 0, 0, 0}, dq[4];
        w[1 + c] = 0.5;
        QuatMul(w, x.data() + b.offset, dq);
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(dx[i], dq[i], 1e-9);
      } else {
        EXPECT_NEAR(dx[0], 1.0, 1e-9);
      }
    }
  }
}

TEST_P(EveryJointType, JsonAndVtkCarryTheState) {
  const Problem p(ExampleChain(type(), 2));
  const VecX x = RandomConfiguration(p, 0.4, 3);
  Report r;
  const nlohmann::json j = SolutionToJson(p, x, r);
  const nlohmann::json& joint = j.at("joints").at(0);
  EXPECT_EQ(joint.at("type"), type().name);
  EXPECT_EQ(joint.at("draw").at("kind"), type().draw_kind);
  double coords[kMaxJointAmbient];
  JointCoordinates(p, 0, x, coords);
  for (const NamedValue& v : p.joint(0).State(coords)) {
    ASSERT_TRUE(joint.contains(v.name)) << v.name << " in " << joint.dump();
    EXPECT_EQ(joint.at(v.name).get<double>(), v.value) << v.name;
  }
  const std::string vtp = ShapeVtp(p, x);
  EXPECT_NE(vtp.find("Name=\"joint_rotation\""), std::string::npos);
  EXPECT_NE(vtp.find("1 joints"), std::string::npos) << vtp.substr(0, 200);
}

// max over the beams' tips (/ total length) and the joint's blocks (an angle in rad, a slide
// / total length, a rotation by the angle between the two quaternions).
double ChainError(const Problem& p, const VecX& x, const ShootingResult& ref, double length) {
  double e = 0;
  for (int b = 0; b < 2; ++b)
    e = std::max(e, (TipPosition(p, x, b) - ref.beams[b].tip_position_W).norm() / length);
  double c[kMaxJointAmbient];
  JointCoordinates(p, 0, x, c);
  const std::vector<double>& r = ref.joint_coordinates.at(0);
  const JointModel& joint = p.joint(0);
  for (int i = 0, a = 0; i < joint.NumCoordinates(); a += AmbientSize(joint.Kind(i)), ++i) {
    switch (joint.Kind(i)) {
      case CoordinateKind::kRotation:
        e = std::max(e, Quat(c[a], c[a + 1], c[a + 2], c[a + 3])
                            .angularDistance(Quat(r[a], r[a + 1], r[a + 2], r[a + 3])));
        break;
      case CoordinateKind::kSlide:
        e = std::max(e, std::abs(c[a] - r[a]) / length);
        break;
      case CoordinateKind::kAngle:
        e = std::max(e, std::abs(c[a] - r[a]));
        break;
    }
  }
  return e;
}

TEST_P(EveryJointType, EverySolverConvergesAtOrderTwoToTheShootingReference) {
  const Scene scene = ExampleChain(type(), 8, false);
  const ShootingResult ref = cases::ShootingExact(scene);
  ASSERT_TRUE(ref.converged) << ref.BriefReport();
  for (const std::string& solver : SolverNames()) {
    double e[2];
    for (int level = 0; level < 2; ++level) {
      const Problem p(ExampleChain(type(), 8 << level, false));
      VecX x = p.x_ref();
      const Report r = MakeSolver(solver)->Solve(p, SolverOptions{}, &x);
      std::string why;
      if (solver == "ceres-energy" && !HasSquaresForm(p, &why)) {
        EXPECT_EQ(r.status, SolverStatus::kInvalidInput) << r.FullReport();
        EXPECT_NE(r.message.find(why), std::string::npos) << r.message;
        e[level] = std::nan("");
        continue;
      }
      ASSERT_TRUE(r.converged()) << solver << " at " << (8 << level) << "\n" << r.FullReport();
      e[level] = ChainError(p, x, ref, scene.TotalLength());
    }
    if (std::isnan(e[0])) continue;
    const double order = std::log2(e[0] / e[1]);
    std::printf("[%s %s] errors %.3e %.3e, order %.3f\n", GetParam().c_str(), solver.c_str(), e[0],
                e[1], order);
    EXPECT_NEAR(order, 2.0, 0.2) << solver << ": errors " << e[0] << ", " << e[1];
  }
}

// `verify` (bench/verify/manufactured.h) on three beams and two joints of the type, with every
// solver and both kinematics: the manufactured state's errors fall at order 2 from 8 to 16
// elements per beam, and at order 4 extrapolated (a joint set by the transmitted force alone
// is exact to rounding: no order).
TEST_P(EveryJointType, VerifyPassesOnAThreeBeamChainWithEverySolver) {
  Scene s = Chain(3, 8, IsoSection(1e3, 5e2, 2.0, 1.5));
  s.joints[0] = s.joints[1] = MakeJointSpec(type().name, ExampleValues(type()));
  for (Kinematics k : {Kinematics::kMidpoint, Kinematics::kHelicoidal})
    for (int levels : {0, 2}) {
      s.kinematics = k;
      VerifyOptions o;
      o.elements = {8, 16};
      o.extrapolate_levels = levels;
      for (const std::string& solver : SolverNames()) {
        const VerifyResult r = Verify(s, *MakeSolver(solver), SolverOptions{}, o);
        EXPECT_TRUE(r.passed) << solver
                              << (k == Kinematics::kMidpoint ? " midpoint" : " helicoidal")
                              << (levels ? " extrapolated" : "") << ": orders " << r.order_position
                              << ", " << r.order_rotation << ", " << r.order_joints << "; "
                              << r.message << "; amplitude " << r.amplitude;
      }
    }
}

std::string ParamName(const ::testing::TestParamInfo<std::string>& i) {
  std::string n = i.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, EveryJointType, ::testing::ValuesIn(JointTypeNames()), ParamName);
INSTANTIATE_TEST_SUITE_P(TestBinary, EveryJointType,
                         ::testing::Values(std::string(kScrewJointType)), ParamName);
INSTANTIATE_TEST_SUITE_P(Plugin, EveryJointType, ::testing::Values(std::string("cubic-pivot")),
                         ParamName);

}  // namespace
}  // namespace jb
