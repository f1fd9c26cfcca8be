// SPDX-License-Identifier: MIT
#include "bench/harness/suite.h"

#include <cmath>
#include <filesystem>

#include "bench/cases/analytic_case.h"
#include "models/scene/scene_reader.h"
#include "models/scene/yaml_fields.h"

namespace jb {
namespace {

using namespace yaml;

const Keys kSuiteKeys = {"name",   "cases",       "scenes",          "solvers",
                         "verify", "meshes",      "tolerances",      "repetitions",
                         "warmup", "max_seconds", "scene_reference", "plugins"};
// A solver entry's own keys; the rest are the options of the registered solvers in a suite's
// scope (DeclaredOptions(kSuiteScope): max_iterations, max_seconds and the solvers' own).
const Keys kSolverEntryKeys = {"name", "label", "max_elements", "extrapolate", "kinematics"};

}  // namespace

std::string DefaultSolverLabel(const SuiteSolver& s) {
  std::string label = s.name;
  if (const auto solver = MakeSolver(s.name))
    for (const OptionSpec& spec : solver->OptionSpecs()) {
      const OptionValue* v = s.options.values.Find(spec.name);
      if (!spec.label || !v || *v == spec.default_value) continue;
      label +=
          "-" + (spec.type == OptionType::kChoice ? ToString(*v) : spec.name + "=" + ToString(*v));
    }
  if (!s.kinematics.empty()) label += "+" + s.kinematics;
  if (s.extrapolate_levels == 2) label += "+extrapolate";
  if (s.extrapolate_levels > 2) label += "+extrapolate" + std::to_string(s.extrapolate_levels);
  return label;
}

namespace {

SuiteSolver ReadSolver(const Field& f, double max_seconds) {
  SuiteSolver s;
  s.options.max_seconds = max_seconds;
  Keys names = SolverNames();
  if (f.node.IsScalar()) {
    s.name = OneOf(f, names);
  } else {
    const std::vector<DeclaredOption> options = DeclaredOptions(kSuiteScope);
    Keys keys = kSolverEntryKeys;
    for (const DeclaredOption& o : options) keys.push_back(o.spec.name);
    const MapView m(f, keys, "a solver name or {name:, ...}");
    s.name = OneOf(m.Required("name", "a solver name"), names);
    const auto solver = MakeSolver(s.name);
    if (auto v = m.Optional("label")) s.label = NonEmptyString(*v, "a column label");
    // Each option is checked against its spec, then against the entry's solver.
    for (const DeclaredOption& o : options)
      if (auto v = m.Optional(o.spec.name)) {
        const OptionValue value = SolverOptionValue(*v, o.spec);
        if (!o.solvers.empty() && !FindSpec(solver->OptionSpecs(), o.spec.name))
          FailAtKey(*v, NotAnOptionMessage(o.spec.name, *solver));
        s.options.Set(o.spec.name, value);
      }
    if (auto v = m.Optional("max_elements"))
      s.max_elements = PositiveInteger(*v, "an element count");
    if (auto v = m.Optional("extrapolate")) {  // a YAML boolean (true, yes, on, ...), 2 or 3
      const std::string* t = PlainScalar(*v);
      s.extrapolate_levels = t && (*t == "2" || *t == "3") ? std::stoi(*t) : Bool(*v) ? 2 : 0;
    }
    if (auto v = m.Optional("kinematics")) s.kinematics = OneOf(*v, {"midpoint", "helicoidal"});
  }
  if (s.label.empty()) s.label = DefaultSolverLabel(s);
  return s;
}

std::vector<std::string> ReadCases(const Field& f) {
  if (f.node.IsScalar() && f.node.Scalar() == "all") return CaseNames();
  std::vector<std::string> out;
  for (const Field& item : Items(f, "`all` or a list of case names")) {
    out.push_back(OneOf(item, CaseNames()));
  }
  return out;
}

Suite ReadSuite(const YAML::Node& root, const std::string& file) {
  const Field rf{root, kRootKey, LineOf(root, 1), LineOf(root, 1), &file};
  const MapView top(rf, kSuiteKeys, "a suite mapping with keys " + Join(kSuiteKeys));
  Suite s;
  s.file = file;
  s.plugins = LoadPlugins(top);  // first: the solver entries may name theirs
  s.name = NonEmptyString(top.Required("name", "a suite name"), "a suite name");
  if (auto f = top.Optional("cases")) s.cases = ReadCases(*f);
  for (const char* key : {"scenes", "verify"})
    if (auto f = top.Optional(key))
      for (const Field& item : Items(*f, "a list of scene files")) {
        std::filesystem::path path = NonEmptyString(item, "a scene file path");
        if (path.is_relative() &&
            std::filesystem::exists(std::filesystem::path(file).parent_path()))
          path = std::filesystem::path(file).parent_path() / path;  // relative to the suite file
        std::vector<std::string>& list = std::string(key) == "scenes" ? s.scenes : s.verify;
        list.push_back(path.lexically_normal().string());
        // The scene's own plug-ins, now: the runs read it on worker threads, which must not
        // register anything.
        LoadScenePlugins(list.back());
      }
  if (auto f = top.Optional("scene_reference")) {
    s.scene_reference = OneOf(*f, {"none", "shooting"});
    if (s.scene_reference == "none") s.scene_reference.clear();
  }
  double max_seconds = 30;
  if (auto f = top.Optional("max_seconds")) max_seconds = Positive(*f, "a time cap in seconds");
  if (auto f = top.Optional("solvers")) {
    for (const Field& item : Items(*f, "a list of solvers"))
      s.solvers.push_back(ReadSolver(item, max_seconds));
  } else {
    for (const auto& n : SolverNames()) {
      SuiteSolver ss{n, n, {}, 1 << 30};
      ss.options.max_seconds = max_seconds;
      s.solvers.push_back(ss);
    }
  }
  for (const Field& item :
       Items(top.Required("meshes", "a list of element counts"), "a list of element counts"))
    s.meshes.push_back(PositiveInteger(item, "an element count"));
  for (const Field& item :
       Items(top.Required("tolerances", "a list of tolerances"), "a list of tolerances"))
    s.tolerances.push_back(Positive(item, "a tolerance"));
  if (auto f = top.Optional("repetitions")) s.repetitions = PositiveInteger(*f, "a count");
  if (auto f = top.Optional("warmup")) s.warmup = Bool(*f);
  if (s.cases.empty() && s.scenes.empty() && s.verify.empty())
    throw InputError(file, rf.line, "cases",
                     "the suite has no case, no scene and no verify entry, expected one");
  return s;
}

SuiteSolver Builtin(const std::string& name, int max_elements, double max_seconds) {
  SuiteSolver s{name, name, {}, max_elements};
  s.options.max_seconds = max_seconds;
  return s;
}

}  // namespace

Suite ReadSuiteString(const std::string& text, const std::string& file_label) {
  const YAML::Node root = LoadSingleDocument(text, file_label, "suite");
  try {
    return ReadSuite(root, file_label);
  } catch (const YAML::Exception& e) {
    FailYaml(file_label, e);
  }
}

Suite ReadSuiteFile(const std::string& path) {
  return ReadSuiteString(ReadTextFile(path, "a readable YAML suite file"), path);
}

// Every case with every solver, plus Richardson rows of newton-rtr (N and 2N, N <= 512), each
// with its own default iteration caps (Solver::Caps), which
// keep the accuracy columns reproducible; a time cap of 20 s per run is only a safety net (a
// run it stops is recorded as max_time).
Suite DefaultSuite() {
  Suite s;
  s.name = "default";
  s.cases = CaseNames();
  for (const auto& n : SolverNames()) s.solvers.push_back(Builtin(n, 1024, 20));
  SuiteSolver richardson = Builtin("newton-rtr", 512, 20);  // 2N <= 1024
  richardson.extrapolate_levels = 2;
  richardson.label = "newton-rtr+extrapolate";
  s.solvers.push_back(richardson);
  s.meshes = {8, 16, 32, 64, 128, 256, 512, 1024};
  s.tolerances = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
  s.repetitions = 1;
  s.warmup = false;
  return s;
}

Suite QuickSuite() {
  Suite s;
  s.name = "quick";
  for (const char* c : {"pure-bending-quarter", "euler-column", "rigid-links-pivot-cosine",
                        "prismatic-stop-active", "ball-chain-oblique"})
    if (MakeCase(c)) s.cases.push_back(c);
  for (const auto& n : SolverNames()) s.solvers.push_back(Builtin(n, 32, 60));
  s.meshes = {8, 16, 32};
  s.tolerances = {1e-6, 1e-9};
  s.repetitions = 2;
  s.warmup = true;
  return s;
}

std::vector<RunSpec> ExpandSuite(const Suite& suite) {
  std::vector<RunSpec> runs;
  auto add = [&](const std::string& name, bool scene, int max_case_elements, bool verify) {
    for (size_t si = 0; si < suite.solvers.size(); ++si)
      for (int n : suite.meshes) {
        if (n > suite.solvers[si].max_elements || n > max_case_elements) continue;
        for (double tol : suite.tolerances) {
          RunSpec r{
              static_cast<int>(runs.size()), name, scene, static_cast<int>(si), n, tol, verify};
          runs.push_back(r);
        }
      }
  };
  for (const auto& c : suite.cases) add(c, false, MakeCase(c)->MaxElements(), false);
  for (const auto& sc : suite.scenes) add(sc, true, 1 << 30, false);
  for (const auto& sc : suite.verify) add(kVerifyPrefix + sc, true, 1 << 30, true);
  return runs;
}

namespace {

nlohmann::json OptionJson(const OptionValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

}  // namespace

// Each entry has every option of a suite's scope: its value, else the solver's default, else
// (an option its solver does not declare) the default of the solver that does.
nlohmann::json Suite::ToJson() const {
  const std::vector<DeclaredOption> options = DeclaredOptions(kSuiteScope);
  nlohmann::json solvers_json = nlohmann::json::array();
  for (const auto& s : solvers) {
    nlohmann::json e = {{"name", s.name},
                        {"label", s.label},
                        {"max_elements", s.max_elements},
                        {"extrapolate", s.extrapolate_levels > 0},
                        {"extrapolate_levels", s.extrapolate_levels},
                        {"kinematics", s.kinematics}};
    const auto solver = MakeSolver(s.name);
    const SolverOptions resolved = solver ? solver->WithDefaults(s.options) : s.options;
    for (const DeclaredOption& o : options)
      e[o.spec.name] =
          OptionJson(resolved.Has(o.spec.name) ? resolved.Get(o.spec.name) : o.spec.default_value);
    solvers_json.push_back(e);
  }
  return {{"name", name},
          {"file", file},
          {"cases", cases},
          {"scenes", scenes},
          {"verify", verify},
          {"solvers", solvers_json},
          {"meshes", meshes},
          {"tolerances", tolerances},
          {"repetitions", repetitions},
          {"warmup", warmup},
          {"scene_reference", scene_reference}};
}

}  // namespace jb
