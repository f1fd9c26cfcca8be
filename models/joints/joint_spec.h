// SPDX-License-Identifier: MIT
// JointSpec: one joint of a scene as the user declared it, its type's name and the validated
// values of the type's scene keys (models/joints/joint_type.h declares the keys of every type).
// The scene reader fills it from a joints[k] mapping; code builds it with MakeJointSpec or the
// helpers of the built-in types below, which check the same ranges and fill the same defaults.
#pragma once

#include <array>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "models/types.h"

namespace jb {

// The spring law of an angle: Q = kappa (1 - cos phi) (the report's (25) with the sign of
// docs/design.md) or the torsional spring kappa phi^2 / 2. Scene words `cosine`, `linear`.
enum class PivotLaw { kCosine, kLinear };
PivotLaw PivotLawFromName(const std::string& word);  // throws std::invalid_argument
const char* PivotLawName(PivotLaw law);

// One key's value: a number, a director index (1..3, as in the file), a flag, a word, a
// 3-vector, or a list of numbers, director indices or words.
class JointValue {
 public:
  using Storage = std::variant<double, int, bool, std::string, Vec3, std::vector<double>,
                               std::vector<int>, std::vector<std::string>>;
  JointValue() = default;
  JointValue(double v) : v_(v) {}
  JointValue(int v) : v_(v) {}
  JointValue(bool v) : v_(v) {}
  JointValue(const char* v) : v_(std::string(v)) {}
  JointValue(std::string v) : v_(std::move(v)) {}
  JointValue(const Vec3& v) : v_(v) {}
  JointValue(std::vector<double> v) : v_(std::move(v)) {}
  JointValue(std::vector<int> v) : v_(std::move(v)) {}
  JointValue(std::vector<std::string> v) : v_(std::move(v)) {}

  template <typename T>
  bool Is() const {
    return std::holds_alternative<T>(v_);
  }
  template <typename T>
  const T& As() const {
    return std::get<T>(v_);
  }
  const Storage& storage() const { return v_; }
  bool operator==(const JointValue& o) const { return v_ == o.v_; }

 private:
  Storage v_ = 0.0;
};

// The text of a value as a scene file would hold it ("2", "[1, 0, 0]", "cosine", "true").
std::string JointValueText(const JointValue& v);

struct JointSpec {
  std::string type = "rigid";                // a registered joint type (`jointbench joints`)
  std::map<std::string, JointValue> values;  // every key of the type, defaults filled
  int line = 0;  // line of the joint's entry in the scene file, for messages

  bool Has(const std::string& key) const { return values.count(key) != 0; }
  // Typed accessors; each throws std::invalid_argument when the key is absent or of another
  // kind (a spec of another type).
  const JointValue& Get(const std::string& key) const;
  double Number(const std::string& key) const;
  int Director(const std::string& key) const;                  // 0-based (the file's 1..3 minus 1)
  std::array<int, 2> Directors(const std::string& key) const;  // 0-based
  const Vec3& Vector(const std::string& key) const;
  const std::string& Word(const std::string& key) const;
  bool Flag(const std::string& key) const;
  const std::vector<double>& Numbers(const std::string& key) const;
  const std::vector<std::string>& Words(const std::string& key) const;
  PivotLaw Law(const std::string& key = "law") const { return PivotLawFromName(Word(key)); }

  // The built-in joints (docs/design.md), for scenes built in code; checked like the file's.
  // Director indices are 0-based here. bound = infinity: no stop.
  static JointSpec Rigid();
  static JointSpec Pivot(int axis_index, double kappa, PivotLaw law = PivotLaw::kCosine);
  static JointSpec Prismatic(const Vec3& axis, double kappa,
                             double bound = std::numeric_limits<double>::infinity(),
                             bool convected = false);
  static JointSpec Cylindrical(int axis_index, double kappa, const Vec3& slide_axis,
                               double kappa_slide,
                               double bound = std::numeric_limits<double>::infinity(),
                               PivotLaw law = PivotLaw::kCosine, bool convected = false);
};

}  // namespace jb
