// SPDX-License-Identifier: MIT
// The checked YAML reading shared by the scene and suite readers (extracted from the scene
// reader so that both report bad input in the same FILE:LINE: key 'x' style).
#include "models/scene/yaml_fields.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "models/plugin.h"

namespace jb::yaml {

[[noreturn]] void Fail(const Field& f, const std::string& what) {
  throw InputError(*f.file, f.line, f.key, what);
}

[[noreturn]] void FailAtKey(const Field& f, const std::string& what) {
  throw InputError(*f.file, f.key_line, f.key, what);
}

// yaml-cpp marks an empty value at the next token, so empty values take `fallback`.
int LineOf(const YAML::Node& n, int fallback) {
  if (n.IsNull() || n.Mark().line < 0) return fallback;
  return n.Mark().line + 1;
}

std::string Join(const Keys& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
  return s;
}

bool Contains(const Keys& words, const std::string& w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}

// "1 joint", "2 joints".
std::string Count(size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string Fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// What the file holds, for the "got ..." part of a message.
std::string Describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return (n.Tag() == "!" ? "the quoted string '" : "'") + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a sequence of " + std::to_string(n.size()) + " items";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an empty value";
  }
}

[[noreturn]] void FailType(const Field& f, const std::string& expected) {
  Fail(f, "got " + Describe(f.node) + ", expected " + expected);
}

// ---------------------------------------------------------------------------------------------
// Mappings and sequences.

namespace {

// Levenshtein distance, case-insensitive (a misspelt key: "lenght", "Gj", "elemnts").
int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for the allowed key nearest to `key` when it is near enough (at most
// a third of its letters changed, or only letter case), else "".
std::string NearestKey(const std::string& key, const Keys& allowed) {
  std::string best;
  int best_d = 1 << 30;
  for (const std::string& k : allowed) {
    const int d = EditDistance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  const int limit = std::max(1, static_cast<int>(std::max(key.size(), best.size())) / 3);
  return !best.empty() && best_d <= limit ? " (did you mean '" + best + "'?)" : "";
}

}  // namespace

MapView::MapView(const Field& self, const Keys& allowed, const std::string& expected)
    : self_(self) {
  if (!self.node.IsMap()) FailType(self, expected);
  for (const auto& kv : self.node) {
    const int key_line = LineOf(kv.first, self.line);
    if (!kv.first.IsScalar()) {
      Fail(Field{kv.first, self.key, key_line, key_line, self.file},
           "has a key that is not a name, expected keys among " + Join(allowed));
    }
    const std::string key = kv.first.Scalar();
    const Field value{kv.second, Path(key), LineOf(kv.second, key_line), key_line, self.file};
    if (!Contains(allowed, key))
      FailAtKey(value,
                "unknown key" + NearestKey(key, allowed) + ", allowed keys: " + Join(allowed));
    if (const Field* first = Find(key)) {
      FailAtKey(value, "duplicate key (first given at line " + std::to_string(first->key_line) +
                           "), expected each key once");
    }
    entries_.emplace_back(key, value);
  }
}

const Field* MapView::Find(const std::string& key) const {
  for (const auto& [k, f] : entries_)
    if (k == key) return &f;
  return nullptr;
}

std::optional<Field> MapView::Optional(const std::string& key) const {
  const Field* f = Find(key);
  return f ? std::optional<Field>(*f) : std::nullopt;
}

Field MapView::Required(const std::string& key, const std::string& expected) const {
  if (const Field* f = Find(key)) return *f;
  throw InputError(*self_.file, self_.line, Path(key), "missing, expected " + expected);
}

void MapView::Restrict(const Keys& allowed, const std::string& what) const {
  for (const auto& [k, f] : entries_) {
    if (!Contains(allowed, k)) {
      FailAtKey(f, "is not a key of " + what + ", allowed keys: " + Join(allowed));
    }
  }
}

// The items of a sequence, with key paths `key[i]`.
std::vector<Field> Items(const Field& f, const std::string& expected) {
  if (!f.node.IsSequence()) FailType(f, expected);
  std::vector<Field> items;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const YAML::Node item = f.node[i];
    const int line = LineOf(item, f.line);
    items.push_back({item, f.key + "[" + std::to_string(i) + "]", line, line, f.file});
  }
  return items;
}

// ---------------------------------------------------------------------------------------------
// Scalars and vectors.

// A plain scalar: YAML reads a quoted "1.0" as a string, not a number.
const std::string* PlainScalar(const Field& f) {
  return f.node.IsScalar() && f.node.Tag() != "!" ? &f.node.Scalar() : nullptr;
}

// Parses a YAML number, including the non-finite .inf and .nan (rejected by the caller).
std::optional<double> ParseDouble(std::string_view s) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const char* t : {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"})
    if (s == t) return kInf;
  for (const char* t : {"-.inf", "-.Inf", "-.INF"})
    if (s == t) return -kInf;
  for (const char* t : {".nan", ".NaN", ".NAN"})
    if (s == t) return std::numeric_limits<double>::quiet_NaN();
  if (!s.empty() && s[0] == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) return std::nullopt;
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (end != s.data() + s.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) return kInf;
  if (ec != std::errc()) return std::nullopt;
  return v;
}

double Number(const Field& f, const std::string& expected) {
  const std::string* s = PlainScalar(f);
  const std::optional<double> v = s ? ParseDouble(*s) : std::nullopt;
  if (!v) FailType(f, expected);
  if (!std::isfinite(*v)) Fail(f, "got " + *s + ", not a finite number, expected " + expected);
  return *v;
}

// A number > 0; `what` names it, e.g. "a length".
double Positive(const Field& f, const std::string& what) {
  const double v = Number(f, what + " > 0");
  if (!(v > 0)) Fail(f, "got " + f.node.Scalar() + ", expected " + what + " > 0");
  return v;
}

int Integer(const Field& f, const std::string& expected) {
  const std::string* s = PlainScalar(f);
  if (s) {
    std::string_view t = *s;
    if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
    int v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (end == t.data() + t.size() && ec == std::errc()) return v;
    if (end == t.data() + t.size() && ec == std::errc::result_out_of_range)
      Fail(f, "got " + *s + ", out of the integer range, expected " + expected);
  }
  Number(f, expected);  // fails on a non-number and on a non-finite number
  Fail(f, "got " + *s + ", not an integer, expected " + expected);
}

// An integer >= 1; `what` names it, e.g. "an element count".
int PositiveInteger(const Field& f, const std::string& what) {
  const int v = Integer(f, what + " (an integer >= 1)");
  if (v < 1) Fail(f, "got " + f.node.Scalar() + ", expected " + what + " >= 1");
  return v;
}

bool Bool(const Field& f) {
  bool b = false;
  if (PlainScalar(f) && YAML::convert<bool>::decode(f.node, b)) return b;
  FailType(f, "true or false");
}

std::string NonEmptyString(const Field& f, const std::string& expected) {
  if (!f.node.IsScalar() || f.node.Scalar().empty()) FailType(f, expected);
  return f.node.Scalar();
}

std::string OneOf(const Field& f, const Keys& names) {
  if (!f.node.IsScalar() || !Contains(names, f.node.Scalar())) FailType(f, "one of " + Join(names));
  return f.node.Scalar();
}

OptionValue SolverOptionValue(const Field& f, const OptionSpec& spec) {
  OptionValue v;
  switch (spec.type) {
    case OptionType::kChoice:
      return OneOf(f, spec.choices);
    case OptionType::kBool:
      return Bool(f);
    case OptionType::kInt:
      v = Integer(f, spec.Expected());
      break;
    case OptionType::kDouble:
      v = Number(f, spec.Expected());
      break;
  }
  if (!spec.Check(v, nullptr)) Fail(f, "got " + f.node.Scalar() + ", expected " + spec.Expected());
  return v;
}

Vec3 Vector3(const Field& f) {
  if (!f.node.IsSequence() || f.node.size() != 3) FailType(f, kVectorExpected);
  const std::vector<Field> items = Items(f, kVectorExpected);
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = Number(items[i], "a number (a component of a 3-vector)");
  return v;
}

// A non-zero 3-vector, normalised.
Vec3 UnitVector(const Field& f) {
  const Vec3 v = Vector3(f);
  if (v.norm() < kMinAxisNorm) {
    Fail(f, "is the zero vector, expected a non-zero direction (it is normalised)");
  }
  return v.normalized();
}

[[noreturn]] void FailYaml(const std::string& file, const YAML::Exception& e) {
  const std::string where =
      e.mark.column >= 0 ? " (column " + std::to_string(e.mark.column + 1) + ")" : "";
  throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, kYamlKey,
                   e.msg + where + ", expected valid YAML");
}

namespace {

// Counts the documents of a stream and where each starts. yaml-cpp 0.7's LoadAll loops for
// ever on a stray ',' in block context (",", ",a", "- a\n,b": found by the fuzzer,
// tests/fuzz/crashes/): the parser then returns empty documents without consuming the token.
// Here a document that starts where the previous one did is that case.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YAML::Node LoadSingleDocument(const std::string& text, const std::string& file,
                              const std::string& what) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts docs;
    // Three documents at most: enough to see a second one, and a stuck one after it.
    for (int k = 0; k < 3 && parser.HandleNextDocument(docs); ++k) {
    }
    for (size_t k = 1; k < docs.starts.size(); ++k) {
      const YAML::Mark& b = docs.starts[k];
      if (docs.starts[k - 1].pos == b.pos)
        throw InputError(file, b.line + 1, kYamlKey,
                         "unexpected '" + text.substr(b.pos, 1) + "' at column " +
                             std::to_string(b.column + 1) +
                             " (a ',' outside [ ] or { }?), expected a YAML " + what);
    }
    if (docs.starts.size() > 1)
      throw InputError(file, docs.starts[1].line + 1, kYamlKey,
                       "a second YAML document, expected one document per " + what + " file");
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    FailYaml(file, e);
  }
}

std::string ReadTextFile(const std::string& path, const std::string& expected) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, kFileKey, "is a directory, expected " + expected);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(
        path, 0, kFileKey,
        std::string("cannot be opened (") + std::strerror(errno) + "), expected " + expected);
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, kFileKey, "cannot be read, expected " + expected);
  return text.str();
}

std::vector<std::string> LoadPlugins(const MapView& top) {
  std::vector<std::string> paths;
  const std::optional<Field> f = top.Optional("plugins");
  if (!f) return paths;
  const std::filesystem::path dir = std::filesystem::path(*f->file).parent_path();
  for (const Field& item : Items(*f, "a list of plug-in files PATH.so")) {
    std::filesystem::path path = NonEmptyString(item, "a plug-in file PATH.so");
    if (path.is_relative() && !dir.empty()) path = dir / path;  // relative to the file's folder
    paths.push_back(path.lexically_normal().string());
    try {
      LoadPlugin(paths.back());
    } catch (const PluginError& e) {
      Fail(item, e.what());
    }
  }
  return paths;
}

}  // namespace jb::yaml
