// SPDX-License-Identifier: MIT
// Checked reading of YAML input files (scenes, suites): every value carries its key path and
// line, and every failure throws InputError `FILE:LINE: key 'x': what is wrong, expected what`.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "models/scene/scene_error.h"
#include "models/types.h"
#include "solvers/solver_options.h"

namespace jb::yaml {

inline constexpr double kMinAxisNorm = 1e-12;  // an axis vector shorter than this is "zero"
inline constexpr char kRootKey[] = "<root>";
inline constexpr char kYamlKey[] = "<yaml>";
inline constexpr char kFileKey[] = "<file>";
inline constexpr char kVectorExpected[] = "a 3-vector such as [0, 0, 1]";

using Keys = std::vector<std::string>;

// A value of the scene file, with what a message about it needs.
struct Field {
  YAML::Node node;
  std::string key;   // key path, e.g. "beams[1].section.EA"
  int line = 0;      // 1-based line of the value (of its key when the value is empty)
  int key_line = 0;  // 1-based line of the key
  const std::string* file = nullptr;
};

[[noreturn]] void Fail(const Field& f, const std::string& what);
[[noreturn]] void FailAtKey(const Field& f, const std::string& what);
[[noreturn]] void FailType(const Field& f, const std::string& expected);
int LineOf(const YAML::Node& n, int fallback);
std::string Join(const Keys& words);
bool Contains(const Keys& words, const std::string& w);
std::string Count(size_t n, const std::string& noun);  // "1 joint", "2 joints"
std::string Fmt(double x);
std::string Describe(const YAML::Node& n);

// A mapping of the file whose keys have been checked: unique, and all from an allowed list.
class MapView {
 public:
  MapView(const Field& self, const Keys& allowed, const std::string& expected);

  bool Has(const std::string& key) const { return Find(key) != nullptr; }
  std::optional<Field> Optional(const std::string& key) const;
  // Fails at the line of this mapping when `key` is missing.
  Field Required(const std::string& key, const std::string& expected) const;
  // Fails on any present key outside `allowed`; `what` names the variant ("a pivot joint").
  void Restrict(const Keys& allowed, const std::string& what) const;

  const Field& self() const { return self_; }
  const std::vector<std::pair<std::string, Field>>& entries() const { return entries_; }

 private:
  const Field* Find(const std::string& key) const;
  std::string Path(const std::string& key) const {
    return self_.key == kRootKey ? key : self_.key + "." + key;
  }

  Field self_;
  std::vector<std::pair<std::string, Field>> entries_;
};

// The items of a sequence, with key paths `key[i]`.
std::vector<Field> Items(const Field& f, const std::string& expected);
const std::string* PlainScalar(const Field& f);
std::optional<double> ParseDouble(std::string_view s);
double Number(const Field& f, const std::string& expected);
double Positive(const Field& f, const std::string& what);
int Integer(const Field& f, const std::string& expected);
int PositiveInteger(const Field& f, const std::string& what);
bool Bool(const Field& f);
std::string NonEmptyString(const Field& f, const std::string& expected);
// The top-level `plugins: [PATH.so, ...]` of a scene or suite (absent: none): each path,
// relative ones to the folder of the file, is loaded now with LoadPlugin (models/plugin.h), so
// that the rest of the file sees its joint types and solvers; a plug-in that cannot be loaded
// fails at its item (`FILE:LINE: key 'plugins[i]': plug-in PATH: ...`). Returns the paths.
std::vector<std::string> LoadPlugins(const MapView& top);
std::string OneOf(const Field& f, const Keys& names);
Vec3 Vector3(const Field& f);
Vec3 UnitVector(const Field& f);  // non-zero, normalised

// The value of a solver option (solvers/solver_options.h) at f: of the spec's type, within its
// choices or range ("got 'x', expected one of lm, dogleg"; "got 0, expected a number > 0").
OptionValue SolverOptionValue(const Field& f, const OptionSpec& spec);

template <class T>
T Choice(const Field& f, const std::vector<std::pair<std::string, T>>& options) {
  Keys names;
  for (const auto& o : options) names.push_back(o.first);
  const std::string name = OneOf(f, names);
  for (const auto& [n, value] : options)
    if (n == name) return value;
  return options.front().second;  // not reached: OneOf checked the name
}

// The root of a text holding exactly one YAML document; `what` names the file kind ("scene").
[[noreturn]] void FailYaml(const std::string& file, const YAML::Exception& e);
YAML::Node LoadSingleDocument(const std::string& text, const std::string& file,
                              const std::string& what);
// The whole text of a file; InputError with key '<file>' and line 0 when it cannot be read.
std::string ReadTextFile(const std::string& path, const std::string& expected);

}  // namespace jb::yaml
