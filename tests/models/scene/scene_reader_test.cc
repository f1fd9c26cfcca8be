// SPDX-License-Identifier: MIT
#include "models/scene/scene_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>

#include "models/scene/scene_error.h"

namespace jb {
namespace {

constexpr char kLabel[] = "inline.yaml";

// A scene text from its lines: line i of the file is element i - 1.
std::string Lines(std::initializer_list<const char*> lines) {
  std::string text;
  for (const char* l : lines) text += std::string(l) + "\n";
  return text;
}

// Reads `yaml` expecting an InputError at `line` on `key` whose message contains `fragment`.
void ExpectInputError(const std::string& yaml, int line, const std::string& key,
                      const std::string& fragment = "") {
  SCOPED_TRACE(yaml);
  try {
    ReadSceneString(yaml, kLabel);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kLabel);
    EXPECT_EQ(e.line(), line);
    EXPECT_EQ(e.key(), key);
    const std::string prefix =
        std::string(kLabel) + ":" + std::to_string(line) + ": key '" + key + "': ";
    EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

constexpr char kSection[] = "    section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}";

// Two beams joined by a joint given on line 12.
std::string TwoBeams(const char* joint, const char* child_rotation = "    rotation: identity") {
  return Lines({"name: t",          //  1
                "beams:",           //  2
                "  - id: b1",       //  3
                "    length: 1.0",  //  4
                "    elements: 4",  //  5
                kSection,           //  6
                "  - id: b2",       //  7
                "    length: 1.0",  //  8
                "    elements: 4",  //  9
                kSection,           // 10
                child_rotation,     // 11
                "joints:",          // 12
                joint});            // 13
}

// One valid beam on lines 1-6, then `more` from line 7 on.
std::string OneBeam(std::initializer_list<const char*> more = {}) {
  std::string text =
      Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2", kSection});
  for (const char* l : more) text += std::string(l) + "\n";
  return text;
}

void ExpectNear(const Mat3& a, const Mat3& b) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-14) << a << "\nvs\n" << b;
}

TEST(SceneReader, ReadsFullScene) {
  const Scene s = ReadSceneString(
      Lines({
          "name: full",  // 1
          "beams:",
          "  - id: b1",
          "    length: 2.0",
          "    elements: 8",  // 5
          "    section: {E: 100.0, G: 40.0, S: 0.5, I: 0.25, GA2: 30.0, curvature0: [0.1, -0.2, "
          "0.3]}",
          "    direction: [1, 1, 0]",
          "  - id: b2",
          "    length: 1.0",
          "    elements: 4",  // 10
          "    section: {EA: 1.0e4, GA: 2.0e3, EI: 3.0, GJ: 4.0, EI1: 5.0}",
          "    rotation: [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]",
          "  - id: b3",
          "    length: 0.5",
          "    elements: 2",  // 15
          kSection,
          "    rotation: {axis: [0, 0, 2], angle: 0.5}",
          "support: {type: pivot, axis: [0, 0, 3]}",
          "joints:",
          "  - {type: cylindrical, axis: 3, slide_axis: [0, 2, 0], kappa: 2.0, kappa_slide: 50.0,",
          "     bound: 0.1, law: linear, convected: true}",
          "  - {type: pivot, axis: 3, kappa: 1.5}",
          "loads:",
          "  - {type: tip_force, beam: b3, value: [0, -1, 0]}",
          "  - {type: distributed_force, beam: b1, value: [0, 0, -9.81]}",  // 25
          "  - {type: tip_moment, beam: b2, value: [0, 0, 6.2832]}",
          "solver: {name: ceres-equilibrium, tolerance: 1.0e-8, max_iterations: 50,",
          "         trust_region: dogleg, linear_solver: dense-qr, integrator: explicit,",
          "         metric: stiffness}",
          "kinematics: helicoidal",
      }),
      kLabel);
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.file, kLabel);
  ASSERT_EQ(s.beams.size(), 3u);
  const BeamSpec& b1 = s.beams[0];
  EXPECT_EQ(b1.id, "b1");
  EXPECT_EQ(b1.length, 2.0);
  EXPECT_EQ(b1.elements, 8);
  EXPECT_EQ(b1.line, 3);
  // (5): EA = E S, GA = G S (GA2 overridden), EI = E I, GJ = 2 G I.
  EXPECT_DOUBLE_EQ(b1.section.EA, 50.0);
  EXPECT_DOUBLE_EQ(b1.section.GA1, 20.0);
  EXPECT_DOUBLE_EQ(b1.section.GA2, 30.0);
  EXPECT_DOUBLE_EQ(b1.section.EI1, 25.0);
  EXPECT_DOUBLE_EQ(b1.section.EI2, 25.0);
  EXPECT_DOUBLE_EQ(b1.section.GJ, 2 * 40.0 * 0.25);
  EXPECT_EQ(b1.section.curvature0, Vec3(0.1, -0.2, 0.3));
  // First beam: d3 = direction (normalised), d1 = the default normal, right-handed frame.
  const Mat3& R_WB = b1.rotation;
  const Vec3 d3 = Vec3(1, 1, 0).normalized();
  EXPECT_LT((R_WB.col(2) - d3).norm(), 1e-15);
  EXPECT_LT((R_WB.col(0) - DefaultNormal(d3)).norm(), 1e-15);
  EXPECT_LT(std::abs(R_WB.col(0).dot(R_WB.col(2))), 1e-15);
  EXPECT_LT((R_WB.transpose() * R_WB - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(R_WB.determinant(), 1.0, 1e-15);
  // Second beam: the rows of R_1 are e^2_i in the basis e^1, so R_PC = R_1^T.
  const BeamSpec& b2 = s.beams[1];
  EXPECT_DOUBLE_EQ(b2.section.EA, 1e4);
  EXPECT_DOUBLE_EQ(b2.section.GA1, 2e3);
  EXPECT_DOUBLE_EQ(b2.section.GA2, 2e3);
  EXPECT_DOUBLE_EQ(b2.section.EI1, 5.0);
  EXPECT_DOUBLE_EQ(b2.section.EI2, 3.0);
  EXPECT_DOUBLE_EQ(b2.section.GJ, 4.0);
  Mat3 R_1;
  R_1 << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  ExpectNear(b2.rotation, R_1.transpose());
  EXPECT_EQ(b2.rotation.col(0), Vec3(0, 1, 0));  // e^2_1 = e^1_2
  // Third beam: axis-angle, the rotation of the child frame in the parent's end frame.
  ExpectNear(s.beams[2].rotation, Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix());
  EXPECT_EQ(s.support.type, SupportType::kPivot);
  EXPECT_EQ(s.support.axis_W, Vec3::UnitZ());
  EXPECT_EQ(s.support.line, 18);
  ASSERT_EQ(s.joints.size(), 2u);
  const JointSpec& j0 = s.joints[0];
  EXPECT_EQ(j0.type, "cylindrical");
  EXPECT_EQ(j0.Director("axis"), 2);
  EXPECT_EQ(j0.Vector("slide_axis"), Vec3::UnitY());
  EXPECT_EQ(j0.Number("kappa"), 2.0);
  EXPECT_EQ(j0.Number("kappa_slide"), 50.0);
  EXPECT_EQ(j0.Number("bound"), 0.1);
  EXPECT_EQ(j0.Law(), PivotLaw::kLinear);
  EXPECT_TRUE(j0.Flag("convected"));
  EXPECT_EQ(j0.line, 20);
  const JointSpec& j1 = s.joints[1];
  EXPECT_EQ(j1.type, "pivot");
  EXPECT_EQ(j1.Director("axis"), 2);
  EXPECT_EQ(j1.Number("kappa"), 1.5);
  EXPECT_EQ(j1.Law(), PivotLaw::kCosine);
  // The code helpers build the same specs as the file.
  EXPECT_EQ(j1.values, JointSpec::Pivot(2, 1.5).values);
  EXPECT_EQ(
      j0.values,
      JointSpec::Cylindrical(2, 2.0, Vec3(0, 2, 0), 50.0, 0.1, PivotLaw::kLinear, true).values);
  ASSERT_EQ(s.loads.size(), 3u);
  EXPECT_EQ(s.loads[0].type, LoadType::kTipForce);
  EXPECT_EQ(s.loads[0].beam, 2);
  EXPECT_EQ(s.loads[0].value_W, Vec3(0, -1, 0));
  EXPECT_EQ(s.loads[1].type, LoadType::kDistributedForce);
  EXPECT_EQ(s.loads[1].beam, 0);
  EXPECT_EQ(s.loads[2].type, LoadType::kTipMoment);
  EXPECT_EQ(s.loads[2].line, 26);
  ASSERT_TRUE(s.solver.has_value());
  EXPECT_EQ(s.solver->name, "ceres-equilibrium");
  EXPECT_EQ(s.solver->options.Double("tolerance"), 1e-8);
  EXPECT_EQ(s.solver->options.Int("max_iterations"), 50);
  EXPECT_EQ(s.solver->options.Choice("trust_region"), "dogleg");
  EXPECT_EQ(s.solver->options.Choice("linear_solver"), "dense-qr");
  EXPECT_EQ(s.solver->options.Choice("integrator"), "explicit");
  EXPECT_EQ(s.solver->options.Choice("metric"), "stiffness");
  EXPECT_EQ(s.solver->option_lines.at("metric"), 29);
  EXPECT_EQ(s.kinematics, Kinematics::kHelicoidal);
}

TEST(SceneReader, AppliesDefaults) {
  const Scene s =
      ReadSceneString(Lines({"name: one", "beams:", "  - {id: b1, length: 1, elements: 2,",
                             "     section: {EA: 1, EI1: 2, EI2: 3, GA1: 4, GA2: 5, GJ: 6}}"}),
                      kLabel);
  ASSERT_EQ(s.beams.size(), 1u);
  EXPECT_TRUE(s.joints.empty());
  EXPECT_TRUE(s.loads.empty());
  EXPECT_FALSE(s.solver.has_value());
  EXPECT_EQ(s.support.type, SupportType::kClamp);
  EXPECT_EQ(s.kinematics, Kinematics::kMidpoint);
  EXPECT_EQ(s.beams[0].section.D(), Vec3(2, 3, 6));
  EXPECT_EQ(s.beams[0].section.C(), Vec3(4, 5, 1));
  // direction [0, 0, 1] and its default normal.
  const Mat3& R = s.beams[0].rotation;
  EXPECT_EQ(R.col(2), Vec3::UnitZ());
  EXPECT_EQ(R.col(0), DefaultNormal(Vec3::UnitZ()));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
  // A prismatic joint without `bound` has no stop.
  const Scene p =
      ReadSceneString(TwoBeams("  - {type: prismatic, axis: [2, 0, 0], kappa: 5}"), kLabel);
  EXPECT_EQ(p.joints[0].Vector("axis"), Vec3::UnitX());
  EXPECT_EQ(p.joints[0].Number("kappa"), 5.0);
  EXPECT_TRUE(std::isinf(p.joints[0].Number("bound")));
  EXPECT_FALSE(p.joints[0].Flag("convected"));
  EXPECT_EQ(p.joints[0].values, JointSpec::Prismatic(Vec3(2, 0, 0), 5).values);
}

TEST(SceneReader, OrthogonalisesNormal) {
  const Scene s =
      ReadSceneString(Lines({"name: n", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                             kSection, "    direction: [2, 0, 0]", "    normal: [1, 1, 0]"}),
                      kLabel);
  const Mat3& R = s.beams[0].rotation;
  EXPECT_LT((R.col(0) - Vec3::UnitY()).norm(), 1e-15);  // Gram-Schmidt on [1, 1, 0]
  EXPECT_LT((R.col(1) - Vec3::UnitZ()).norm(), 1e-15);  // d2 = d3 x d1
  EXPECT_LT((R.col(2) - Vec3::UnitX()).norm(), 1e-15);
}

TEST(SceneReader, ReadsExampleScenes) {
  const std::string dir = std::string(JB_SOURCE_DIR) + "/data/scenes/";
  const Scene pivot = ReadSceneFile(dir + "two_link_pivot.yaml");
  EXPECT_EQ(pivot.file, dir + "two_link_pivot.yaml");
  EXPECT_EQ(pivot.name, "two-link-pivot");
  ASSERT_EQ(pivot.joints.size(), 1u);
  EXPECT_EQ(pivot.joints[0].type, "pivot");
  EXPECT_EQ(pivot.joints[0].Director("axis"), 0);
  // The default normal makes the pivot axis d_1 normal to the plane of the load [0, -1, 0].
  EXPECT_EQ(pivot.beams[0].rotation.col(0), Vec3::UnitZ());
  EXPECT_EQ(pivot.solver->options.Double("tolerance"), 1e-10);
  const Scene prismatic = ReadSceneFile(dir + "prismatic_stop.yaml");
  EXPECT_EQ(prismatic.joints[0].Number("bound"), 0.01);
  const Scene cylindrical = ReadSceneFile(dir + "cylindrical.yaml");
  EXPECT_EQ(cylindrical.joints[0].type, "cylindrical");
  // The shared director d_2 is the z axis, the bending axis of the load in the x-y plane.
  const int i = cylindrical.joints[0].Director("axis");
  EXPECT_EQ(cylindrical.beams[0].rotation.col(i), Vec3::UnitZ());
  const Scene moment = ReadSceneFile(dir + "cantilever_moment.yaml");
  const Mat3& R = moment.beams[0].rotation;
  EXPECT_EQ(R.col(1), Vec3::UnitZ());  // the moment [0, 0, pi] bends about d_2
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
  EXPECT_EQ(moment.loads[0].type, LoadType::kTipMoment);
}

// ---------------------------------------------------------------------------------------------
// One test per class of bad input.

TEST(SceneReader, RejectsMissingFile) {
  try {
    ReadSceneFile("/nonexistent/scene.yaml");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scene.yaml");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "<file>");
  }
}

TEST(SceneReader, RejectsUnknownKey) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    lenght: 1.0"}), 4,
                   "beams[0].lenght",
                   "unknown key (did you mean 'length'?), allowed keys: id, length");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elemnts: 2"}), 5,
                   "beams[0].elemnts", "(did you mean 'elements'?)");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    zzz: 2"}), 5,
                   "beams[0].zzz", "unknown key, allowed keys");  // nothing near: no guess
  ExpectInputError(OneBeam({"solvers: {}"}), 7, "solvers", "allowed keys: name, beams");
  ExpectInputError(TwoBeams("  - {type: prismatic, axis: [1, 0, 0], kappa: 1, law: linear}"), 13,
                   "joints[0].law", "not a key of a prismatic joint");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section: {EA: 1, GA: 1, EI: 1, GJ: 1, Gj: 1}"}),
                   6, "beams[0].section.Gj", "unknown key (did you mean 'GJ'?)");
  ExpectInputError(OneBeam({"support: {type: clamp, axis: [0, 0, 1]}"}), 7, "support.axis",
                   "not a key of a clamp support");
  ExpectInputError(Lines({"name: t", "name: u"}), 2, "name", "duplicate key");
}

TEST(SceneReader, RejectsMissingKey) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    elements: 4", kSection}), 3,
                   "beams[0].length", "missing");
  ExpectInputError(Lines({"# no name", "beams: []"}), 2, "name", "missing");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section:", "      EA: 1", "      GA: 1", "      GJ: 1"}),
                   7, "beams[0].section.EI", "missing");
  ExpectInputError(TwoBeams("  - {type: pivot, axis: 1}"), 13, "joints[0].kappa", "missing");
}

TEST(SceneReader, RejectsWrongType) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: abc"}), 4,
                   "beams[0].length", "got 'abc', expected a length > 0");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: \"1.0\""}), 4,
                   "beams[0].length", "quoted string");
  ExpectInputError(Lines({"name: t", "beams: 3"}), 2, "beams", "expected a sequence of beams");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          kSection, "    direction: [1, 0]"}),
                   7, "beams[0].direction", "a sequence of 2 items, expected a 3-vector");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          kSection, "    direction: [1, x, 0]"}),
                   7, "beams[0].direction[1]", "got 'x'");
  ExpectInputError(TwoBeams("  - {type: pivot, axis: [1, 0, 0], kappa: 1}"), 13, "joints[0].axis",
                   "expected a director index 1, 2 or 3");
  ExpectInputError(TwoBeams("  - {type: prismatic, axis: 1, kappa: 1}"), 13, "joints[0].axis",
                   "expected a 3-vector");
  ExpectInputError(TwoBeams("  - {type: prismatic, axis: [1, 0, 0], kappa: 1, convected: 2}"), 13,
                   "joints[0].convected", "expected true or false");
  ExpectInputError(TwoBeams("  - {type: hinge}"), 13, "joints[0].type",
                   "expected one of rigid, pivot, prismatic, cylindrical");
  ExpectInputError(Lines({"- a", "- b"}), 1, "<root>", "expected a scene mapping");
  ExpectInputError("", 1, "<root>", "got an empty value");
  ExpectInputError(TwoBeams("  - {type: rigid}", "    rotation: [[1, 0, 0], [0, 1, 0]]"), 11,
                   "beams[1].rotation", "expected `identity`");
}

TEST(SceneReader, RejectsYamlSyntaxError) {
  ExpectInputError(
      Lines({"name: t", "beams:", "  - id: b1", "    section: {EA: 1, GA: 1", "    length: 1"}), 5,
      "<yaml>", "expected valid YAML");
  ExpectInputError(Lines({"name: t", "  beams: 1"}), 2, "<yaml>", "expected valid YAML");
  // The line of the '---' that starts the second document.
  ExpectInputError(Lines({"name: t", "---", "name: u"}), 2, "<yaml>", "second YAML document");
  // yaml-cpp 0.7's LoadAll loops for ever on these (the fuzzer's find, tests/fuzz/crashes/).
  ExpectInputError(",", 1, "<yaml>", "unexpected ','");
  ExpectInputError(Lines({"- a", ",b"}), 2, "<yaml>", "unexpected ','");
}

TEST(SceneReader, RejectsNonPositiveLength) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 0"}), 4,
                   "beams[0].length", "got 0, expected a length > 0");
  ExpectInputError(Lines({"name: t", "beams:", "  - {id: b1, length: -1.5}"}), 3, "beams[0].length",
                   "got -1.5, expected a length > 0");
}

TEST(SceneReader, RejectsNonPositiveStiffness) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section: {EA: 1, GA: 1, EI: 0, GJ: 1}"}),
                   6, "beams[0].section.EI", "got 0, expected a bending stiffness > 0");
  ExpectInputError(
      Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
             "    section:", "      E: -200", "      G: 80", "      S: 1", "      I: 1"}),
      7, "beams[0].section.E", "expected a Young's modulus > 0");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section: {EA: 1, GA: 1, EI: 1, GJ: 1, GA2: -3}"}),
                   6, "beams[0].section.GA2", "expected a stiffness > 0");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section: {E: 1e200, G: 1, S: 1e200, I: 1}"}),
                   6, "beams[0].section", "gives EA = inf");
}

TEST(SceneReader, RejectsBadElementCount) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 0"}),
                   5, "beams[0].elements", "got 0, expected an element count >= 1");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: -3"}),
                   5, "beams[0].elements", "expected an element count >= 1");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 1.5"}),
                   5, "beams[0].elements", "got 1.5, not an integer");
  ExpectInputError(OneBeam({"solver: {max_iterations: 2.0}"}), 7, "solver.max_iterations",
                   "not an integer");
}

TEST(SceneReader, RejectsNonPositiveSpringStiffness) {
  ExpectInputError(TwoBeams("  - {type: pivot, axis: 1, kappa: 0}"), 13, "joints[0].kappa",
                   "got 0, expected a pivot spring stiffness > 0");
  ExpectInputError(TwoBeams("  - {type: prismatic, axis: [1, 0, 0], kappa: -2}"), 13,
                   "joints[0].kappa", "expected a slide spring stiffness > 0");
  ExpectInputError(TwoBeams("  - {type: cylindrical, axis: 3, slide_axis: [1, 0, 0], kappa: 1, "
                            "kappa_slide: 0}"),
                   13, "joints[0].kappa_slide", "expected a slide spring stiffness > 0");
}

TEST(SceneReader, RejectsNonPositiveBound) {
  ExpectInputError(TwoBeams("  - {type: prismatic, axis: [1, 0, 0], kappa: 1, bound: 0}"), 13,
                   "joints[0].bound", "got 0, expected a bound");
  ExpectInputError(TwoBeams("  - {type: cylindrical, axis: 3, slide_axis: [1, 0, 0], kappa: 1, "
                            "kappa_slide: 1, bound: -0.1}"),
                   13, "joints[0].bound", "got -0.1");
}

TEST(SceneReader, RejectsZeroAxisVector) {
  ExpectInputError(TwoBeams("  - {type: prismatic, axis: [0, 0, 0], kappa: 1}"), 13,
                   "joints[0].axis", "zero vector");
  ExpectInputError(OneBeam({"support: {type: pivot, axis: [0, 0, 0]}"}), 7, "support.axis",
                   "zero vector");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          kSection, "    direction: [0, 0, 0]"}),
                   7, "beams[0].direction", "zero vector");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          kSection, "    direction: [1, 0, 0]", "    normal: [-2, 0, 0]"}),
                   8, "beams[0].normal", "parallel to `direction`");
}

TEST(SceneReader, RejectsAxisIndexOutsideOneToThree) {
  ExpectInputError(TwoBeams("  - {type: pivot, axis: 0, kappa: 1}"), 13, "joints[0].axis",
                   "got 0, expected a director index 1, 2 or 3");
  ExpectInputError(TwoBeams("  - {type: cylindrical, axis: 4, slide_axis: [1, 0, 0], kappa: 1, "
                            "kappa_slide: 1}"),
                   13, "joints[0].axis", "got 4");
}

TEST(SceneReader, RejectsJointCountOtherThanBeamsMinusOne) {
  const std::string two_joints = TwoBeams("  - {type: rigid}\n  - {type: rigid}");
  ExpectInputError(two_joints, 13, "joints", "has 2 joints for 2 beams, expected beams - 1 = 1");
  ExpectInputError(TwoBeams("  []"), 13, "joints", "has 0 joints");
  // Without `joints`, two beams: the key is missing from the top-level mapping.
  std::string no_joints = TwoBeams("");
  no_joints = no_joints.substr(0, no_joints.find("joints:"));
  ExpectInputError(no_joints, 1, "joints", "missing");
}

TEST(SceneReader, RejectsLoadOnUnknownBeam) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          kSection, "loads:", "  - {type: tip_force, beam: b1, value: [0, 1, 0]}",
                          "  - type: tip_force", "    beam: b7", "    value: [0, 1, 0]"}),
                   10, "loads[1].beam", "got 'b7', not a beam id, expected one of b1");
  ExpectInputError(
      Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2", kSection,
             "loads:", "  - {type: tip_moment, beam: b1, value: [0, 0, 0]}"}),
      8, "loads[0].value", "is zero");
}

TEST(SceneReader, RejectsNaN) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: .nan"}), 4,
                   "beams[0].length", "got .nan, not a finite number");
  ExpectInputError(
      Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2", kSection,
             "loads:", "  - {type: tip_force, beam: b1, value: [0, nan, 0]}"}),
      8, "loads[0].value[1]", "not a finite number");
}

TEST(SceneReader, RejectsInfinity) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section: {EA: .inf, GA: 1, EI: 1, GJ: 1}"}),
                   6, "beams[0].section.EA", "got .inf, not a finite number");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section: {EA: 1, GA: 1, EI: 1, GJ: 1, curvature0: [0, -.inf, 0]}"}),
                   6, "beams[0].section.curvature0[1]", "not a finite number");
  ExpectInputError(TwoBeams("  - {type: prismatic, axis: [1, 0, 0], kappa: 1, bound: .inf}"), 13,
                   "joints[0].bound", "omit it for no stop");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1e999"}), 4,
                   "beams[0].length", "not a finite number");
}

TEST(SceneReader, RejectsDuplicateBeamId) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          kSection, "  - id: b1"}),
                   7, "beams[1].id", "duplicate beam id 'b1' (also beams[0])");
}

TEST(SceneReader, RejectsMixedSectionForms) {
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section:", "      EA: 1", "      GA: 1", "      E: 1"}),
                   9, "beams[0].section.E", "mixes the section forms");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          "    section: {E: 1, G: 1, S: 1, I: 1, GJ: 2}"}),
                   6, "beams[0].section.GJ", "mixes the section forms");
}

TEST(SceneReader, RejectsPivotWhoseChildRotationDoesNotKeepAxis) {
  // A quarter turn about d_3 keeps director 3 but turns director 1.
  const char* about_z = "    rotation: {axis: [0, 0, 1], angle: 1.5707963267948966}";
  EXPECT_NO_THROW(
      ReadSceneString(TwoBeams("  - {type: pivot, axis: 3, kappa: 1}", about_z), kLabel));
  ExpectInputError(TwoBeams("  - {type: pivot, axis: 1, kappa: 1}", about_z), 13, "joints[0].axis",
                   "must keep director 1");
  ExpectInputError(TwoBeams("  - {type: cylindrical, axis: 2, slide_axis: [1, 0, 0], kappa: 1, "
                            "kappa_slide: 1}",
                            "    rotation: [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]"),
                   13, "joints[0].axis", "must keep director 2");
}

TEST(SceneReader, RejectsNonRotationMatrix) {
  ExpectInputError(TwoBeams("  - {type: rigid}", "    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]"),
                   11, "beams[1].rotation", "is not orthogonal");
  ExpectInputError(
      TwoBeams("  - {type: rigid}", "    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]"), 11,
      "beams[1].rotation", "has determinant -1");
  ExpectInputError(Lines({"name: t", "beams:", "  - id: b1", "    length: 1", "    elements: 2",
                          kSection, "    rotation: identity"}),
                   7, "beams[0].rotation", "only for the beams after the first");
}

}  // namespace
}  // namespace jb

namespace jb {
namespace {

// (9): the pivot support's axis u_0 must be one of the first beam's reference directors.
TEST(SceneReaderPivotSupport, AxisMustBeAReferenceDirector) {
  const std::string head =
      "name: s\nbeams:\n  - id: b1\n    length: 1.0\n    elements: 4\n"
      "    section: {EA: 1, GA: 1, EI: 1, GJ: 1}\n    direction: [1, 0, 0]\n";
  const Scene ok = ReadSceneString(head + "support: {type: pivot, axis: [0, 0, -1]}\n", "p.yaml");
  EXPECT_EQ(ok.support.type, SupportType::kPivot);
  try {
    ReadSceneString(head + "support: {type: pivot, axis: [0, 1, 1]}\n", "p.yaml");
    ADD_FAILURE() << "an oblique pivot axis was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 8);
    EXPECT_EQ(e.key(), "support.axis");
  }
}

}  // namespace
}  // namespace jb
