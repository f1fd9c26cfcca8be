// SPDX-License-Identifier: MIT
// The joint type registry (models/joints/joint_type.h): the registered descriptions, the specs
// built in code (checked and completed like the file's), the reader's messages generated from
// the registry, the unknowns built from the models alone, and the outputs' state and drawing
// hints.
#include "models/joints/joint_type.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "bench/harness/joint_state.h"
#include "bench/harness/solution_json.h"
#include "models/joints/joint_model.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "tests/test_scenes.h"

namespace jb {
namespace {

using namespace jb::testing;

TEST(JointTypes, BuiltInsAreRegisteredInOrderWithDocumentedKeys) {
  const std::vector<std::string> names = JointTypeNames();
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4),
            (std::vector<std::string>{"rigid", "pivot", "prismatic", "cylindrical"}));
  std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size());
  for (const JointType& t : JointTypes()) {
    SCOPED_TRACE(t.name);
    EXPECT_FALSE(t.doc.empty());
    EXPECT_FALSE(t.draw_kind.empty());
    EXPECT_TRUE(t.make != nullptr);
    std::set<std::string> keys;
    for (const JointKey& k : t.keys) {
      EXPECT_TRUE(keys.insert(k.name).second) << k.name;
      EXPECT_NE(k.name, "type");
      EXPECT_FALSE(k.doc.empty()) << k.name;
      EXPECT_FALSE(k.expected.empty()) << k.name;
      EXPECT_FALSE(KeyTypeText(k).empty()) << k.name;
    }
  }
  const std::vector<std::string> all = AllJointKeys();
  EXPECT_EQ(all.front(), "type");
  for (const char* k : {"axis", "kappa", "law", "slide_axis", "kappa_slide", "bound", "convected"})
    EXPECT_NE(std::find(all.begin(), all.end(), k), all.end()) << k;
}

// The scene contract of the built-ins: what is required, the defaults, the value types.
TEST(JointTypes, BuiltInKeysKeepTheSceneContract) {
  const JointType& pivot = *FindJointType("pivot");
  EXPECT_TRUE(pivot.FindKey("axis")->required);
  EXPECT_EQ(pivot.FindKey("axis")->kind, KeyKind::kDirector);
  EXPECT_TRUE(pivot.FindKey("kappa")->required);
  EXPECT_EQ(KeyTypeText(*pivot.FindKey("kappa")), "number > 0");
  EXPECT_EQ(KeyDefaultText(*pivot.FindKey("law")), "cosine");
  EXPECT_EQ(KeyTypeText(*pivot.FindKey("law")), "cosine | linear");
  const JointType& prismatic = *FindJointType("prismatic");
  EXPECT_EQ(prismatic.FindKey("axis")->kind, KeyKind::kUnitVector);
  EXPECT_EQ(KeyDefaultText(*prismatic.FindKey("bound")), "none (no stop)");
  EXPECT_EQ(KeyDefaultText(*prismatic.FindKey("convected")), "false");
  EXPECT_EQ(prismatic.FindKey("law"), nullptr);
  const JointType& cylindrical = *FindJointType("cylindrical");
  for (const char* k : {"axis", "kappa", "slide_axis", "kappa_slide"})
    EXPECT_TRUE(cylindrical.FindKey(k)->required) << k;
  EXPECT_TRUE(FindJointType("rigid")->keys.empty());
  EXPECT_EQ(FindJointType("hinge"), nullptr);
}

TEST(JointSpecs, CodeSpecsAreCheckedAndCompleted) {
  const JointSpec p = JointSpec::Pivot(0, 2.0);
  EXPECT_EQ(p.type, "pivot");
  EXPECT_EQ(p.Director("axis"), 0);
  EXPECT_EQ(p.Number("kappa"), 2.0);
  EXPECT_EQ(p.Law(), PivotLaw::kCosine);
  const JointSpec s = JointSpec::Prismatic(Vec3(0, 3, 0), 5);
  EXPECT_EQ(s.Vector("axis"), Vec3::UnitY());  // normalised, as the reader does
  EXPECT_TRUE(std::isinf(s.Number("bound")));
  EXPECT_FALSE(s.Flag("convected"));
  // An int is taken for a number; the defaults are filled.
  const JointSpec m = MakeJointSpec("pivot", {{"axis", 3}, {"kappa", 4}});
  EXPECT_EQ(m.Number("kappa"), 4.0);
  EXPECT_EQ(m.Word("law"), "cosine");
  EXPECT_EQ(JointSpec::Rigid().values.size(), 0u);
  EXPECT_THROW(MakeJointSpec("hinge", {}), std::invalid_argument);
  EXPECT_THROW(MakeJointSpec("pivot", {{"axis", 1}}), std::invalid_argument);  // kappa missing
  EXPECT_THROW(JointSpec::Pivot(0, 0.0), std::invalid_argument);               // kappa > 0
  EXPECT_THROW(JointSpec::Pivot(3, 1.0), std::invalid_argument);               // axis 1..3
  EXPECT_THROW(MakeJointSpec("pivot", {{"axis", 1}, {"kappa", 1}, {"bound", 1}}),
               std::invalid_argument);  // not its key
  EXPECT_THROW(MakeJointSpec("pivot", {{"axis", 1}, {"kappa", 1}, {"law", "cubic"}}),
               std::invalid_argument);
  EXPECT_THROW(JointSpec::Prismatic(Vec3::Zero(), 1.0), std::invalid_argument);
  EXPECT_THROW(JointSpec::Prismatic(Vec3::UnitX(), 1.0, -1.0), std::invalid_argument);
  // Accessors of another kind or another type's key say so.
  EXPECT_THROW(p.Vector("axis"), std::invalid_argument);
  EXPECT_THROW(p.Number("kappa_slide"), std::invalid_argument);
}

std::string TwoBeams(const std::string& joint) {
  return "name: t\nbeams:\n"
         "  - {id: b1, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
         "  - {id: b2, length: 1, elements: 2, section: {EA: 1, GA: 1, EI: 1, GJ: 1}}\n"
         "joints:\n  - " +
         joint + "\n";
}

std::string ReadError(const std::string& yaml) {
  try {
    ReadSceneString(yaml, "j.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The reader's lists come from the registry: the type names of an unknown `type`, every
// registered key for an unknown key (with the nearest one), the type's keys for another type's.
TEST(JointSpecs, ReaderMessagesComeFromTheRegistry) {
  std::string names;
  for (const auto& n : JointTypeNames()) names += (names.empty() ? "" : ", ") + n;
  EXPECT_NE(ReadError(TwoBeams("{type: hinge}")).find("expected one of " + names),
            std::string::npos);
  std::string keys;
  for (const auto& k : AllJointKeys()) keys += (keys.empty() ? "" : ", ") + k;
  const std::string unknown = ReadError(TwoBeams("{type: pivot, axis: 1, kapa: 2}"));
  EXPECT_NE(unknown.find("key 'joints[0].kapa': unknown key (did you mean 'kappa'?), allowed "
                         "keys: " +
                         keys),
            std::string::npos)
      << unknown;
  EXPECT_NE(ReadError(TwoBeams("{type: rigid, kappa: 2}"))
                .find("is not a key of a rigid joint, allowed keys: type"),
            std::string::npos);
  EXPECT_NE(ReadError(TwoBeams("{axis: 1}")).find("missing, expected rigid, pivot"),
            std::string::npos);
  // A file's spec equals the code's.
  const Scene s = ReadSceneString(TwoBeams("{type: prismatic, axis: [0, 0, 2], kappa: 3}"), "j");
  EXPECT_EQ(s.joints[0].values, JointSpec::Prismatic(Vec3::UnitZ(), 3).values);
}

// Problem takes a joint's unknowns from its model: count, kinds and bounds.
TEST(JointModels, ProblemBlocksAreTheModelsCoordinates) {
  Scene s = Chain(3, 2, IsoSection(1e3, 1e3, 1, 1));
  s.joints = {JointSpec::Cylindrical(0, 1.0, Vec3::UnitX(), 2.0, 0.25),
              JointSpec::Prismatic(Vec3::UnitY(), 3.0)};
  const Problem p(s);
  for (int k = 0; k < p.num_joints(); ++k) {
    const JointModel& m = p.joint(k);
    const auto& cb = p.joint_layout(k).coord_blocks;
    ASSERT_EQ(static_cast<int>(cb.size()), m.NumCoordinates());
    for (int i = 0; i < m.NumCoordinates(); ++i) {
      const Block& b = p.blocks()[cb[i]];
      EXPECT_EQ(b.kind,
                m.Kind(i) == CoordinateKind::kAngle ? BlockKind::kAngle : BlockKind::kSlide);
      EXPECT_EQ(b.lower, m.LowerBound(i));
      EXPECT_EQ(b.upper, m.UpperBound(i));
    }
  }
  EXPECT_EQ(p.joint(0).CoordinateName(0), "angle");
  EXPECT_EQ(p.joint(0).CoordinateName(1), "slide");
  EXPECT_EQ(p.blocks()[p.joint_layout(0).coord_blocks[1]].upper, 0.25);
  EXPECT_TRUE(std::isinf(p.blocks()[p.joint_layout(1).coord_blocks[0]].upper));
}

// The outputs' state and drawing hints of the built-ins, the JSON's contract keys kept.
TEST(JointModels, StateAndDrawingHints) {
  Scene s = Chain(4, 2, IsoSection(1e3, 1e3, 1, 1));
  s.joints = {JointSpec::Pivot(0, 1.0), JointSpec::Prismatic(Vec3(1, 1, 0), 3.0, 0.1, true),
              JointSpec::Cylindrical(1, 1.0, Vec3::UnitX(), 2.0)};
  const Problem p(s);
  VecX x = RandomConfiguration(p, 0.2, 7);
  const Block& slide = p.blocks()[p.joint_layout(1).coord_blocks[0]];
  x[slide.offset] = slide.upper;  // on its stop
  const auto frames = NodeFrames(p, x);
  const struct {
    const char* type;
    const char* kind;
    std::vector<std::string> names;
  } expected[3] = {{"pivot", "pivot", {"angle"}},
                   {"prismatic", "sleeve", {"slide"}},
                   {"cylindrical", "pivot+sleeve", {"angle", "slide"}}};
  const nlohmann::json j = SolutionToJson(p, x, Report{});
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const JointState st = JointStateAt(p, x, k);
    EXPECT_EQ(st.type, expected[k].type);
    EXPECT_EQ(st.draw_kind, expected[k].kind);
    ASSERT_EQ(st.values.size(), expected[k].names.size());
    for (size_t i = 0; i < st.values.size(); ++i) {
      EXPECT_EQ(st.values[i].first, expected[k].names[i]);
      EXPECT_EQ(st.values[i].second, JointCoordinate(p, x, k, static_cast<int>(i)));
    }
    EXPECT_EQ(st.at_bound, k == 1);
    const Mat3 R_P = frames[k].back().q.toRotationMatrix();
    // The pivot's axis is the shared director at the state; a convected slide axis turns.
    if (k == 0) EXPECT_LT((st.draw_axes.at(0) - R_P.col(0)).norm(), 1e-14);
    if (k == 2) EXPECT_LT((st.draw_axes.at(0) - R_P.col(1)).norm(), 1e-14);
    if (k == 1) {
      const Vec3 c = R_P * (p.beams()[k].q_ref.back().conjugate() * Vec3(1, 1, 0).normalized());
      EXPECT_LT((st.draw_axes.at(0) - c).norm(), 1e-14);
    }
    const nlohmann::json& jj = j["joints"][k];
    for (const char* key : {"type", "angle", "slide", "at_bound", "draw"})
      EXPECT_TRUE(jj.contains(key)) << key;
    EXPECT_EQ(jj["angle"].get<double>(), st.angle);
    EXPECT_EQ(jj["slide"].get<double>(), st.slide);
    EXPECT_EQ(jj["draw"]["kind"], expected[k].kind);
    EXPECT_EQ(jj["draw"]["values"].get<std::vector<std::string>>(), expected[k].names);
    EXPECT_EQ(jj["draw"]["axes"].size(), st.draw_axes.size());
  }
}

}  // namespace
}  // namespace jb
