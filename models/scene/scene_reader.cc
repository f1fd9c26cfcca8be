// SPDX-License-Identifier: MIT
#include "models/scene/scene_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "models/joints/joint_type.h"
#include "models/scene/scene_error.h"
#include "models/scene/yaml_fields.h"
#include "solvers/solver.h"

namespace jb {
namespace {

// Thresholds of the geometric checks.
constexpr double kParallelSine = 1e-6;       // sin(normal, direction) below this: parallel
constexpr double kRotationTolerance = 1e-9;  // |R R^T - I|, |det R - 1|, |R e_i - e_i|

using namespace yaml;

const Keys kTopKeys = {"name",  "beams",  "support",    "joints",
                       "loads", "solver", "kinematics", "plugins"};
const Keys kBeamKeys = {"id", "length", "elements", "section", "direction", "normal", "rotation"};
const Keys kStiffnessForm = {"EA", "GA", "EI", "GJ"};
const Keys kModulusForm = {"E", "G", "S", "I"};
const Keys kSectionKeys = {"EA", "GA",  "EI",  "GJ",  "E",   "G",         "S",
                           "I",  "GA1", "GA2", "EI1", "EI2", "curvature0"};

constexpr char kSectionExpected[] = "a section mapping {EA:, GA:, EI:, GJ:} or {E:, G:, S:, I:}";
constexpr char kRotationExpected[] =
    "`identity`, a 3x3 list of rows [[..], [..], [..]] or {axis: [x, y, z], angle: radians}";

// ---------------------------------------------------------------------------------------------
// Beams.

// Which of the two forms of (5) a section uses; fails on the first key that mixes them.
bool UsesModulusForm(const MapView& m) {
  std::optional<bool> modulus;
  for (const auto& [key, field] : m.entries()) {
    const bool in_modulus = Contains(kModulusForm, key);
    if (!in_modulus && !Contains(kStiffnessForm, key)) continue;
    if (modulus && *modulus != in_modulus) {
      FailAtKey(field,
                "mixes the section forms {EA, GA, EI, GJ} and {E, G, S, I}, expected one form "
                "only (GA1, GA2, EI1, EI2 may override either)");
    }
    modulus = in_modulus;
  }
  return modulus.value_or(false);
}

double SectionValue(const MapView& m, const std::string& key, const std::string& what) {
  return Positive(m.Required(key, what + " > 0 (" + std::string(kSectionExpected) + ")"), what);
}

Section SectionFromStiffnesses(const MapView& m) {
  Section s;
  s.EA = SectionValue(m, "EA", "an axial stiffness");
  if (m.Has("GA") || !(m.Has("GA1") && m.Has("GA2")))
    s.GA1 = s.GA2 = SectionValue(m, "GA", "a shear stiffness");
  if (m.Has("EI") || !(m.Has("EI1") && m.Has("EI2")))
    s.EI1 = s.EI2 = SectionValue(m, "EI", "a bending stiffness");
  s.GJ = SectionValue(m, "GJ", "a torsional stiffness");
  return s;
}

// The report's isotropic section (5): EA = E S, GA = G S, EI = E I, GJ = 2 G I.
Section SectionFromModuli(const MapView& m) {
  const double E = SectionValue(m, "E", "a Young's modulus");
  const double G = SectionValue(m, "G", "a shear modulus");
  const double S = SectionValue(m, "S", "a section area");
  const double I = SectionValue(m, "I", "a second moment of area");
  Section s;
  s.EA = E * S;
  s.GA1 = s.GA2 = G * S;
  s.EI1 = s.EI2 = E * I;
  s.GJ = 2 * G * I;
  return s;
}

Section ReadSection(const Field& f) {
  const MapView m(f, kSectionKeys, kSectionExpected);
  Section s = UsesModulusForm(m) ? SectionFromModuli(m) : SectionFromStiffnesses(m);
  const std::pair<const char*, double*> overrides[] = {
      {"GA1", &s.GA1}, {"GA2", &s.GA2}, {"EI1", &s.EI1}, {"EI2", &s.EI2}};
  for (const auto& [key, value] : overrides)
    if (auto g = m.Optional(key)) *value = Positive(*g, "a stiffness");
  if (auto g = m.Optional("curvature0")) s.curvature0 = Vector3(*g);
  const std::pair<const char*, double> derived[] = {{"EA", s.EA},   {"GA1", s.GA1}, {"GA2", s.GA2},
                                                    {"EI1", s.EI1}, {"EI2", s.EI2}, {"GJ", s.GJ}};
  for (const auto& [key, value] : derived) {
    if (!std::isfinite(value) || !(value > 0)) {
      Fail(f, std::string("gives ") + key + " = " + Fmt(value) +
                  ", expected finite stiffnesses > 0 (check the magnitudes of E, G, S, I)");
    }
  }
  return s;
}

// Gram-Schmidt: the part of `normal` orthogonal to the unit direction d3, normalised.
Vec3 OrthogonalNormal(const Field& f, const Vec3& d3) {
  const Vec3 n = UnitVector(f);
  const Vec3 n_perp = n - n.dot(d3) * d3;
  if (n_perp.norm() < kParallelSine) {
    Fail(f,
         "is parallel to `direction`, expected a vector not parallel to it (its part "
         "orthogonal to the direction becomes d_1)");
  }
  return n_perp.normalized();
}

// R_WB = [d1 d2 d3] of the first beam at s = 0.
Mat3 FirstBeamFrame(const MapView& m) {
  Vec3 d3 = Vec3::UnitZ();
  if (auto f = m.Optional("direction")) d3 = UnitVector(*f);
  Vec3 d1 = DefaultNormal(d3);
  if (auto f = m.Optional("normal")) d1 = OrthogonalNormal(*f, d3);
  return FrameFromDirectionNormal(d3, d1);
}

void CheckRotationMatrix(const Field& f, const Mat3& M) {
  const double orthogonality = (M * M.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > kRotationTolerance) {
    Fail(f, "is not orthogonal (max |R R^T - I| = " + Fmt(orthogonality) +
                "), expected a rotation matrix, orthogonal within 1e-9");
  }
  const double det = M.determinant();
  if (std::abs(det - 1) > kRotationTolerance) {
    Fail(f, "has determinant " + Fmt(det) + ", expected +1 (a rotation, not a reflection)");
  }
}

// The matrix R_1 of (1), given by rows: row i holds the components of e^2_i in the basis e^1.
Mat3 RotationFromRows(const Field& f) {
  if (f.node.size() != 3) FailType(f, kRotationExpected);
  const std::vector<Field> rows = Items(f, kRotationExpected);
  Mat3 M;
  for (int i = 0; i < 3; ++i) {
    if (!rows[i].node.IsSequence() || rows[i].node.size() != 3) {
      FailType(rows[i], "a row of 3 numbers of a 3x3 rotation matrix");
    }
    const std::vector<Field> cells = Items(rows[i], "a row of 3 numbers");
    for (int j = 0; j < 3; ++j) M(i, j) = Number(cells[j], "a number (a rotation matrix entry)");
  }
  CheckRotationMatrix(f, M);
  return M;
}

Mat3 RotationFromAxisAngle(const Field& f) {
  const MapView m(f, {"axis", "angle"}, kRotationExpected);
  const Vec3 axis = UnitVector(m.Required("axis", "a rotation axis, a 3-vector"));
  const double angle = Number(m.Required("angle", "an angle in radians"), "an angle in radians");
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// R_PC of a later beam, the rotation of its frame relative to its parent's end frame.
Mat3 RelativeRotation(const std::optional<Field>& f) {
  if (!f) return Mat3::Identity();
  if (f->node.IsScalar() && f->node.Scalar() == "identity") return Mat3::Identity();
  if (f->node.IsSequence()) return RotationFromRows(*f).transpose();  // R_PC = R_1^T
  if (f->node.IsMap()) return RotationFromAxisAngle(*f);
  FailType(*f, kRotationExpected);
}

void CheckFrameKeys(const MapView& m, int index) {
  if (index == 0) {
    if (auto f = m.Optional("rotation")) {
      FailAtKey(*f,
                "is only for the beams after the first (relative to the previous beam's "
                "end), expected `direction` and `normal` on the first beam");
    }
    return;
  }
  for (const char* key : {"direction", "normal"}) {
    if (auto f = m.Optional(key)) {
      FailAtKey(*f,
                "is only for the first beam, expected `rotation` (relative to the previous "
                "beam's end frame) on later beams");
    }
  }
}

// Beam number `index`, after the beams `previous`.
BeamSpec ReadBeam(const Field& f, const std::vector<BeamSpec>& previous) {
  const int index = static_cast<int>(previous.size());
  const MapView m(f, kBeamKeys, "a beam mapping with keys id, length, elements, section");
  CheckFrameKeys(m, index);
  BeamSpec b;
  const Field id = m.Required("id", "a beam id such as b1");
  b.id = NonEmptyString(id, "a beam id such as b1");
  for (size_t j = 0; j < previous.size(); ++j) {
    if (previous[j].id == b.id) {
      Fail(id, "duplicate beam id '" + b.id + "' (also beams[" + std::to_string(j) +
                   "]), expected unique ids");
    }
  }
  b.length = Positive(m.Required("length", "a length > 0"), "a length");
  b.elements = PositiveInteger(m.Required("elements", "an element count (an integer >= 1)"),
                               "an element count");
  b.section = ReadSection(m.Required("section", kSectionExpected));
  b.rotation = index == 0 ? FirstBeamFrame(m) : RelativeRotation(m.Optional("rotation"));
  b.line = f.line;
  return b;
}

std::vector<BeamSpec> ReadBeams(const Field& f) {
  const std::vector<Field> items = Items(f, "a sequence of beams");
  if (items.empty()) Fail(f, "is empty, expected at least one beam");
  std::vector<BeamSpec> beams;
  for (const Field& item : items) beams.push_back(ReadBeam(item, beams));
  return beams;
}

// ---------------------------------------------------------------------------------------------
// Support, joints, loads, solver.

// (9): d_{j0}(0) = u_0 for one reference director of the first beam; otherwise the reference
// configuration would not be admissible.
void CheckPivotAxis(const Field& f, const Vec3& u0, const Mat3& R_ref) {
  const double best = (R_ref.transpose() * u0).cwiseAbs().maxCoeff();
  if (best < 1 - kRotationTolerance)
    Fail(f, "is not parallel to a reference director of the first beam (max |u_0 . d_j| = " +
                Fmt(best) + "), expected u_0 = +-d_j (9)");
}

std::string OrList(const Keys& words);

JointSpec ReadJointKeys(const MapView& m, const Field& f, const std::string& type_name,
                        const JointChain& chain);

// The support's type words: clamp, pivot, then every joint type but pivot (a joint to the
// ground).
Keys SupportTypeNames() {
  Keys names = {"clamp", "pivot"};
  for (const std::string& t : JointTypeNames())
    if (t != "pivot") names.push_back(t);
  return names;
}

SupportSpec ReadSupport(const Field& f, const Mat3& R_ref) {
  Keys keys = AllJointKeys();
  keys.push_back("axis");
  const MapView m(f, keys, "a support mapping such as {type: clamp}");
  SupportSpec s;
  s.line = f.line;
  const Keys names = SupportTypeNames();
  const std::string type = OneOf(m.Required("type", OrList(names)), names);
  s.type = type == "clamp"   ? SupportType::kClamp
           : type == "pivot" ? SupportType::kPivot
                             : SupportType::kJoint;
  if (s.type == SupportType::kJoint) {
    s.joint = ReadJointKeys(m, f, type, JointChain{Mat3::Identity(), 0});
    return s;
  }
  if (s.type == SupportType::kClamp) {
    m.Restrict({"type"}, "a clamp support");
    return s;
  }
  m.Restrict({"type", "axis"}, "a pivot support");
  const Field axis = m.Required("axis", "the pivot axis u_0 of (9), a 3-vector");
  s.axis_W = UnitVector(axis);
  CheckPivotAxis(axis, s.axis_W, R_ref);
  return s;
}

// Joints: each is validated against the keys of its registered type (models/joints/joint_type.h).

int DirectorIndex(const Field& f, const std::string& expected) {
  const int i = Integer(f, expected);
  if (i < 1 || i > 3) Fail(f, "got " + f.node.Scalar() + ", expected " + expected);
  return i;
}

double KeyNumber(const Field& f, const JointKey& key) {
  const double v = Number(f, key.expected);
  if (!key.Accepts(v)) Fail(f, "got " + f.node.Scalar() + ", expected " + key.expected);
  return v;
}

// The items of a list of key.size entries.
std::vector<Field> KeyItems(const Field& f, const JointKey& key) {
  if (!f.node.IsSequence() || static_cast<int>(f.node.size()) != key.size) {
    FailType(f, key.expected);
  }
  return Items(f, key.expected);
}

JointValue ReadJointValue(const Field& f, const JointKey& key) {
  switch (key.kind) {
    case KeyKind::kNumber:
      return KeyNumber(f, key);
    case KeyKind::kDirector:
      return DirectorIndex(f, key.expected);
    case KeyKind::kUnitVector:
      return UnitVector(f);
    case KeyKind::kChoice:
      return OneOf(f, key.choices);
    case KeyKind::kBool:
      return Bool(f);
    case KeyKind::kNumbers: {
      std::vector<double> xs;
      if (key.broadcast && f.node.IsScalar())
        return std::vector<double>(key.size, KeyNumber(f, key));
      for (const Field& item : KeyItems(f, key)) xs.push_back(KeyNumber(item, key));
      return xs;
    }
    case KeyKind::kDirectorPair: {
      JointKey pair = key;
      pair.size = 2;
      std::vector<int> ij;
      for (const Field& item : KeyItems(f, pair)) ij.push_back(DirectorIndex(item, key.expected));
      if (ij[0] == ij[1]) {
        Fail(f, "got [" + std::to_string(ij[0]) + ", " + std::to_string(ij[1]) + "], expected " +
                    key.expected);
      }
      return ij;
    }
    case KeyKind::kChoices: {
      if (f.node.IsScalar()) return std::vector<std::string>(key.size, OneOf(f, key.choices));
      std::vector<std::string> words;
      for (const Field& item : KeyItems(f, key)) words.push_back(OneOf(item, key.choices));
      return words;
    }
  }
  FailType(f, key.expected);
}

// "rigid, pivot, prismatic or cylindrical".
std::string OrList(const Keys& words) {
  std::string s;
  for (size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return s;
}

JointSpec ReadJoint(const Field& f, const std::vector<BeamSpec>& beams, int k) {
  const MapView m(f, AllJointKeys(), "a joint mapping such as {type: pivot, axis: 1, kappa: 2.0}");
  const Keys names = JointTypeNames();
  const std::string type = OneOf(m.Required("type", OrList(names)), names);
  return ReadJointKeys(m, f, type, JointChain{beams[k + 1].rotation, k + 1});
}

// The keys of a joint of type `type_name` in mapping m (field f), checked against the chain.
JointSpec ReadJointKeys(const MapView& m, const Field& f, const std::string& type_name,
                        const JointChain& chain) {
  JointSpec j;
  j.line = f.line;
  j.type = type_name;
  const JointType& type = *FindJointType(j.type);
  Keys allowed = {"type"};
  for (const JointKey& key : type.keys) allowed.push_back(key.name);
  m.Restrict(allowed, "a " + type.name + " joint");
  for (const JointKey& key : type.keys) {
    if (auto g = m.Optional(key.name)) {
      j.values[key.name] = ReadJointValue(*g, key);
    } else {
      if (key.required) m.Required(key.name, key.expected);  // fails: missing
      j.values[key.name] = key.default_value;
    }
  }
  if (type.check) {
    if (const auto error = type.check(j, chain)) {
      const std::optional<Field> at = m.Optional(error->key);
      Fail(at ? *at : f, error->message);
    }
  }
  return j;
}

std::vector<JointSpec> ReadJoints(const MapView& top, const std::vector<BeamSpec>& beams) {
  const size_t expected = beams.size() - 1;
  const std::string what =
      "a sequence of " + std::to_string(expected) + " joints (one per consecutive pair of beams)";
  const std::optional<Field> f = top.Optional("joints");
  if (!f && expected == 0) return {};
  const Field list = f ? *f : top.Required("joints", what);
  const std::vector<Field> items = list.node.IsNull() ? std::vector<Field>() : Items(list, what);
  if (items.size() != expected) {
    Fail(list, "has " + Count(items.size(), "joint") + " for " + Count(beams.size(), "beam") +
                   ", expected beams - 1 = " + std::to_string(expected));
  }
  std::vector<JointSpec> joints;
  for (size_t k = 0; k < items.size(); ++k)
    joints.push_back(ReadJoint(items[k], beams, static_cast<int>(k)));
  return joints;
}

LoadSpec ReadLoad(const Field& f, const Scene& scene) {
  const MapView m(f, {"type", "beam", "value", "polynomial"},
                  "a load mapping such as {type: tip_force, beam: b1, value: [0, -1, 0]}");
  LoadSpec l;
  l.line = f.line;
  l.type = Choice<LoadType>(
      m.Required("type", "tip_force, tip_moment, distributed_force or distributed_moment"),
      {{"tip_force", LoadType::kTipForce},
       {"distributed_force", LoadType::kDistributedForce},
       {"tip_moment", LoadType::kTipMoment},
       {"distributed_moment", LoadType::kDistributedMoment}});
  const Field beam = m.Required("beam", "a beam id");
  l.beam = scene.BeamIndex(NonEmptyString(beam, "a beam id"));
  if (l.beam < 0) {
    Keys ids;
    for (const auto& b : scene.beams) ids.push_back(b.id);
    Fail(beam, "got '" + beam.node.Scalar() + "', not a beam id, expected one of " + Join(ids));
  }
  const std::optional<Field> polynomial = m.Optional("polynomial");
  if (polynomial) {
    if (!l.Distributed())
      Fail(*polynomial,
           "only a distributed_force or distributed_moment varies along its beam; "
           "expected `value` for a tip load");
    if (m.Has("value"))
      Fail(*polynomial,
           "given with `value`, expected one of them: `value: [x, y, z]` for a "
           "constant density or `polynomial: [[c0x, c0y, c0z], ...]` in s / l");
    constexpr char kPolynomial[] =
        "a non-empty sequence of 3-vectors (coefficients of (s/l)^0, (s/l)^1, ...), such as "
        "[[0, -1, 0], [0, 0.5, 0]]";
    for (const Field& c : Items(*polynomial, kPolynomial)) l.polynomial_W.push_back(Vector3(c));
    if (l.polynomial_W.empty()) Fail(*polynomial, std::string("is empty, expected ") + kPolynomial);
    l.value_W = l.polynomial_W[0];
    return l;
  }
  const Field value = m.Required(
      "value", l.Distributed()
                   ? std::string(kVectorExpected) + " (or `polynomial: [[c0x, c0y, c0z], ...]`)"
                   : std::string(kVectorExpected));
  l.value_W = Vector3(value);
  if (l.type == LoadType::kTipMoment && l.value_W.norm() == 0) {
    Fail(value, "is zero, expected a non-zero moment (its direction M/|M| is the fixed axis)");
  }
  return l;
}

std::vector<LoadSpec> ReadLoads(const std::optional<Field>& f, const Scene& scene) {
  if (!f || f->node.IsNull()) return {};
  std::vector<LoadSpec> loads;
  for (const Field& item : Items(*f, "a sequence of loads")) loads.push_back(ReadLoad(item, scene));
  return loads;
}

// The keys: `name`, then the options of the registered solvers (solvers/solver.h
// DeclaredOptions) that a scene can give.
SolverSpec ReadSolver(const Field& f) {
  const std::vector<DeclaredOption> options = DeclaredOptions(kSceneScope);
  Keys keys = {"name"};
  for (const DeclaredOption& o : options) keys.push_back(o.spec.name);
  const MapView m(f, keys, "a solver mapping such as {name: ceres-energy, tolerance: 1.0e-10}");
  SolverSpec s;
  s.line = f.line;
  if (auto g = m.Optional("name")) s.name = NonEmptyString(*g, "a solver name");
  for (const DeclaredOption& o : options)
    if (auto g = m.Optional(o.spec.name)) {
      s.options.Set(o.spec.name, SolverOptionValue(*g, o.spec));
      s.option_lines[o.spec.name] = g->key_line;
    }
  return s;
}

Scene ReadScene(const YAML::Node& root, const std::string& file) {
  const Field root_field{root, kRootKey, LineOf(root, 1), LineOf(root, 1), &file};
  const MapView top(root_field, kTopKeys, "a scene mapping with keys " + Join(kTopKeys));
  Scene scene;
  scene.file = file;
  scene.plugins = LoadPlugins(top);  // first: joints and the solver block may be theirs
  scene.name = NonEmptyString(top.Required("name", "a scene name"), "a scene name");
  scene.beams = ReadBeams(top.Required("beams", "a sequence of beams"));
  if (auto f = top.Optional("support")) scene.support = ReadSupport(*f, scene.beams[0].rotation);
  scene.joints = ReadJoints(top, scene.beams);
  scene.loads = ReadLoads(top.Optional("loads"), scene);
  if (auto f = top.Optional("solver")) scene.solver = ReadSolver(*f);
  if (auto f = top.Optional("kinematics")) {
    scene.kinematics = Choice<Kinematics>(
        *f, {{"midpoint", Kinematics::kMidpoint}, {"helicoidal", Kinematics::kHelicoidal}});
  }
  return scene;
}

}  // namespace

Scene ReadSceneString(const std::string& yaml_text, const std::string& file_label) {
  const YAML::Node root = LoadSingleDocument(yaml_text, file_label, "scene");
  try {
    return ReadScene(root, file_label);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks types before use
    FailYaml(file_label, e);
  }
}

std::vector<std::string> LoadScenePlugins(const std::string& path) {
  std::optional<MapView> top;
  YAML::Node root;
  try {
    root =
        LoadSingleDocument(yaml::ReadTextFile(path, "a readable YAML scene file"), path, "scene");
    const Field root_field{root, kRootKey, LineOf(root, 1), LineOf(root, 1), &path};
    top.emplace(root_field, kTopKeys, "a scene mapping with keys " + Join(kTopKeys));
  } catch (const InputError&) {
    return {};  // reported by ReadSceneFile
  }
  return LoadPlugins(*top);
}

Scene ReadSceneFile(const std::string& path) {
  return ReadSceneString(yaml::ReadTextFile(path, "a readable YAML scene file"), path);
}

}  // namespace jb
