// SPDX-License-Identifier: MIT
#include "models/joints/joint_type.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "models/joints/joint_model.h"

namespace jb {
namespace {

constexpr double kRotationTolerance = 1e-9;  // |R_PC e_i - e_i| of the kept director (13)

std::string Number(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

template <typename T, typename F>
std::string List(const std::vector<T>& items, F text) {
  std::string s = "[";
  for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + text(items[i]);
  return s + "]";
}

std::string Words(const std::vector<std::string>& words, const char* separator) {
  std::string s;
  for (size_t i = 0; i < words.size(); ++i) s += (i ? separator : "") + words[i];
  return s;
}

std::string RangeText(const JointKey& k) {
  if (std::isinf(k.min)) return "";
  return (k.min_exclusive ? " > " : " >= ") + Number(k.min);
}

bool Contains(const std::vector<std::string>& words, const std::string& w) {
  for (const auto& x : words)
    if (x == w) return true;
  return false;
}

[[noreturn]] void Invalid(const std::string& what) { throw std::invalid_argument(what); }

// Checks `v` against `key` and brings it to the reader's form (ints taken for numbers, unit
// vectors normalised, a single choice word for all items); "" or what is expected.
std::string Canonical(const JointKey& key, JointValue* v) {
  const std::string expected = "expected " + key.expected;
  switch (key.kind) {
    case KeyKind::kNumber: {
      double x;
      if (v->Is<double>())
        x = v->As<double>();
      else if (v->Is<int>())
        x = v->As<int>();
      else
        return expected;
      if (!std::isfinite(x) || !key.Accepts(x)) return "got " + Number(x) + ", " + expected;
      *v = x;
      return "";
    }
    case KeyKind::kDirector:
      if (!v->Is<int>() || v->As<int>() < 1 || v->As<int>() > 3) return expected;
      return "";
    case KeyKind::kUnitVector:
      if (!v->Is<Vec3>() || !v->As<Vec3>().allFinite() || v->As<Vec3>().norm() < 1e-12)
        return expected;
      *v = Vec3(v->As<Vec3>().normalized());
      return "";
    case KeyKind::kChoice:
      if (!v->Is<std::string>() || !Contains(key.choices, v->As<std::string>())) return expected;
      return "";
    case KeyKind::kBool:
      return v->Is<bool>() ? "" : expected;
    case KeyKind::kNumbers: {
      std::vector<double> xs;
      if (key.broadcast && (v->Is<double>() || v->Is<int>()))
        xs.assign(key.size, v->Is<double>() ? v->As<double>() : v->As<int>());
      else if (v->Is<std::vector<double>>())
        xs = v->As<std::vector<double>>();
      else if (v->Is<std::vector<int>>())
        for (int i : v->As<std::vector<int>>()) xs.push_back(i);
      else
        return expected;
      if (static_cast<int>(xs.size()) != key.size) return expected;
      for (double x : xs)
        if (!std::isfinite(x) || !key.Accepts(x)) return "got " + Number(x) + ", " + expected;
      *v = xs;
      return "";
    }
    case KeyKind::kDirectorPair: {
      if (!v->Is<std::vector<int>>()) return expected;
      const auto& ij = v->As<std::vector<int>>();
      if (ij.size() != 2 || ij[0] == ij[1]) return expected;
      for (int i : ij)
        if (i < 1 || i > 3) return expected;
      return "";
    }
    case KeyKind::kChoices: {
      std::vector<std::string> words;
      if (v->Is<std::string>())
        words.assign(key.size, v->As<std::string>());
      else if (v->Is<std::vector<std::string>>())
        words = v->As<std::vector<std::string>>();
      else
        return expected;
      if (static_cast<int>(words.size()) != key.size) return expected;
      for (const auto& w : words)
        if (!Contains(key.choices, w)) return expected;
      *v = words;
      return "";
    }
  }
  return expected;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Values and specs.

PivotLaw PivotLawFromName(const std::string& word) {
  if (word == "cosine") return PivotLaw::kCosine;
  if (word == "linear") return PivotLaw::kLinear;
  Invalid("unknown spring law '" + word + "', expected cosine or linear");
}

const char* PivotLawName(PivotLaw law) { return law == PivotLaw::kCosine ? "cosine" : "linear"; }

std::string JointValueText(const JointValue& v) {
  struct Visitor {
    std::string operator()(double x) const { return Number(x); }
    std::string operator()(int i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Vec3& x) const {
      return "[" + Number(x[0]) + ", " + Number(x[1]) + ", " + Number(x[2]) + "]";
    }
    std::string operator()(const std::vector<double>& xs) const { return List(xs, Number); }
    std::string operator()(const std::vector<int>& is) const {
      return List(is, [](int i) { return std::to_string(i); });
    }
    std::string operator()(const std::vector<std::string>& ws) const {
      return List(ws, [](const std::string& w) { return w; });
    }
  };
  return std::visit(Visitor{}, v.storage());
}

const JointValue& JointSpec::Get(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) Invalid("a " + type + " joint has no value '" + key + "'");
  return it->second;
}

namespace {
template <typename T>
const T& Typed(const JointSpec& s, const std::string& key, const char* kind) {
  const JointValue& v = s.Get(key);
  if (!v.Is<T>()) Invalid("the value '" + key + "' of a " + s.type + " joint is not " + kind);
  return v.As<T>();
}
}  // namespace

double JointSpec::Number(const std::string& key) const {
  return Typed<double>(*this, key, "a number");
}
int JointSpec::Director(const std::string& key) const {
  return Typed<int>(*this, key, "a director index") - 1;
}
std::array<int, 2> JointSpec::Directors(const std::string& key) const {
  const auto& ij = Typed<std::vector<int>>(*this, key, "a pair of director indices");
  if (ij.size() != 2) Invalid("the value '" + key + "' is not a pair of director indices");
  return {ij[0] - 1, ij[1] - 1};
}
const Vec3& JointSpec::Vector(const std::string& key) const {
  return Typed<Vec3>(*this, key, "a 3-vector");
}
const std::string& JointSpec::Word(const std::string& key) const {
  return Typed<std::string>(*this, key, "a word");
}
bool JointSpec::Flag(const std::string& key) const { return Typed<bool>(*this, key, "a flag"); }
const std::vector<double>& JointSpec::Numbers(const std::string& key) const {
  return Typed<std::vector<double>>(*this, key, "a list of numbers");
}
const std::vector<std::string>& JointSpec::Words(const std::string& key) const {
  return Typed<std::vector<std::string>>(*this, key, "a list of words");
}

JointSpec JointSpec::Rigid() { return MakeJointSpec("rigid", {}); }

JointSpec JointSpec::Pivot(int axis_index, double kappa, PivotLaw law) {
  return MakeJointSpec("pivot",
                       {{"axis", axis_index + 1}, {"kappa", kappa}, {"law", PivotLawName(law)}});
}

JointSpec JointSpec::Prismatic(const Vec3& axis, double kappa, double bound, bool convected) {
  std::vector<std::pair<std::string, JointValue>> v = {
      {"axis", axis}, {"kappa", kappa}, {"convected", convected}};
  if (!std::isinf(bound)) v.push_back({"bound", bound});
  return MakeJointSpec("prismatic", v);
}

JointSpec JointSpec::Cylindrical(int axis_index, double kappa, const Vec3& slide_axis,
                                 double kappa_slide, double bound, PivotLaw law, bool convected) {
  std::vector<std::pair<std::string, JointValue>> v = {
      {"axis", axis_index + 1},     {"kappa", kappa},
      {"law", PivotLawName(law)},   {"slide_axis", slide_axis},
      {"kappa_slide", kappa_slide}, {"convected", convected}};
  if (!std::isinf(bound)) v.push_back({"bound", bound});
  return MakeJointSpec("cylindrical", v);
}

// ---------------------------------------------------------------------------------------------
// Keys.

JointKey JointKey::Above(double m) const {
  JointKey k = *this;
  k.min = m;
  k.min_exclusive = true;
  return k;
}

JointKey JointKey::AtLeast(double m) const {
  JointKey k = *this;
  k.min = m;
  k.min_exclusive = false;
  return k;
}

JointKey JointKey::Default(JointValue v, std::string text) const {
  JointKey k = *this;
  k.required = false;
  k.default_value = std::move(v);
  k.default_text = std::move(text);
  return k;
}

JointKey JointKey::OrOne() const {
  JointKey k = *this;
  k.broadcast = true;
  return k;
}

JointKey NumberKey(std::string name, std::string expected, std::string doc) {
  JointKey k;
  k.name = std::move(name);
  k.kind = KeyKind::kNumber;
  k.expected = std::move(expected);
  k.doc = std::move(doc);
  return k;
}

JointKey DirectorKey(std::string name, std::string doc) {
  JointKey k = NumberKey(std::move(name), "a director index 1, 2 or 3", std::move(doc));
  k.kind = KeyKind::kDirector;
  return k;
}

JointKey UnitVectorKey(std::string name, std::string expected, std::string doc) {
  JointKey k = NumberKey(std::move(name), std::move(expected), std::move(doc));
  k.kind = KeyKind::kUnitVector;
  return k;
}

JointKey ChoiceKey(std::string name, std::vector<std::string> choices, std::string doc) {
  JointKey k = NumberKey(std::move(name), "one of " + Words(choices, ", "), std::move(doc));
  k.kind = KeyKind::kChoice;
  k.choices = std::move(choices);
  return k.Default(k.choices.front());
}

JointKey BoolKey(std::string name, std::string doc) {
  JointKey k = NumberKey(std::move(name), "true or false", std::move(doc));
  k.kind = KeyKind::kBool;
  return k.Default(false);
}

JointKey NumberListKey(std::string name, int size, std::string expected, std::string doc) {
  JointKey k = NumberKey(std::move(name), std::move(expected), std::move(doc));
  k.kind = KeyKind::kNumbers;
  k.size = size;
  return k;
}

JointKey DirectorPairKey(std::string name, std::string doc) {
  JointKey k = NumberKey(std::move(name), "a pair [i, j] of different director indices 1, 2 or 3",
                         std::move(doc));
  k.kind = KeyKind::kDirectorPair;
  return k;
}

JointKey ChoicesKey(std::string name, std::vector<std::string> choices, int size, std::string doc) {
  const std::string one = Words(choices, ", ");
  JointKey k = NumberKey(std::move(name),
                         "one of " + one + ", or a list of " + std::to_string(size) + " of them",
                         std::move(doc));
  k.kind = KeyKind::kChoices;
  k.choices = std::move(choices);
  k.size = size;
  return k.Default(std::vector<std::string>(size, k.choices.front()), k.choices.front());
}

std::string KeyTypeText(const JointKey& k) {
  const std::string size = std::to_string(k.size);
  switch (k.kind) {
    case KeyKind::kNumber:
      return "number" + RangeText(k);
    case KeyKind::kDirector:
      return "director index 1..3";
    case KeyKind::kUnitVector:
      return "3-vector != 0 (normalised)";
    case KeyKind::kChoice:
      return Words(k.choices, " | ");
    case KeyKind::kBool:
      return "true | false";
    case KeyKind::kNumbers:
      return (k.broadcast ? "number, or list of " : "list of ") + size + " numbers, each" +
             RangeText(k);
    case KeyKind::kDirectorPair:
      return "pair [i, j] of director indices 1..3, i != j";
    case KeyKind::kChoices:
      return Words(k.choices, " | ") + ", or a list of " + size + " of them";
  }
  return "?";
}

std::string KeyDefaultText(const JointKey& k) {
  if (k.required) return "required";
  return k.default_text.empty() ? JointValueText(k.default_value) : k.default_text;
}

const JointKey* JointType::FindKey(const std::string& key) const {
  for (const JointKey& k : keys)
    if (k.name == key) return &k;
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// The registry.

const JointType* FindJointType(const std::string& name) {
  for (const JointType& t : JointTypes())
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> JointTypeNames() {
  std::vector<std::string> names;
  for (const JointType& t : JointTypes()) names.push_back(t.name);
  return names;
}

std::vector<std::string> AllJointKeys() {
  std::vector<std::string> keys = {"type"};
  for (const JointType& t : JointTypes())
    for (const JointKey& k : t.keys)
      if (!Contains(keys, k.name)) keys.push_back(k.name);
  return keys;
}

JointSpec MakeJointSpec(const std::string& type,
                        const std::vector<std::pair<std::string, JointValue>>& values) {
  const JointType* t = FindJointType(type);
  if (!t)
    Invalid("unknown joint type '" + type + "', expected one of " + Words(JointTypeNames(), ", "));
  JointSpec spec;
  spec.type = type;
  for (const auto& [name, value] : values) {
    const JointKey* key = t->FindKey(name);
    if (!key) Invalid("a " + type + " joint has no key '" + name + "'");
    if (spec.Has(name)) Invalid("key '" + name + "' given twice");
    JointValue v = value;
    const std::string error = Canonical(*key, &v);
    if (!error.empty()) Invalid("key '" + name + "' of a " + type + " joint: " + error);
    spec.values[name] = v;
  }
  for (const JointKey& key : t->keys) {
    if (spec.Has(key.name)) continue;
    if (key.required) Invalid("key '" + key.name + "' of a " + type + " joint: missing");
    JointValue v = key.default_value;
    Canonical(key, &v);  // a choice list's default: one word per item
    spec.values[key.name] = v;
  }
  return spec;
}

std::unique_ptr<JointModel> MakeJointModel(const JointSpec& spec, const Quat& q_P_ref,
                                           const Mat3& R_PC) {
  const JointType* t = FindJointType(spec.type);
  if (!t) Invalid("unknown joint type '" + spec.type + "'");
  return t->make(spec, JointFrames{q_P_ref, R_PC});
}

std::optional<JointCheckError> CheckKeptDirector(const JointSpec& spec, const std::string& key,
                                                 const JointChain& chain) {
  const int axis = spec.Director(key);
  const Vec3 e = Vec3::Unit(axis);
  if ((chain.R_PC * e - e).norm() <= kRotationTolerance) return std::nullopt;
  const std::string i = std::to_string(axis + 1);
  return JointCheckError{key, "the child's `rotation` (beams[" + std::to_string(chain.child) +
                                  "].rotation) must keep director " + i + " (R_1 e_" + i + " = e_" +
                                  i + " within 1e-9), expected a rotation about d_" + i +
                                  " or another axis index"};
}

}  // namespace jb
