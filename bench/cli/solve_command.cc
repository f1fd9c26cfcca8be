// SPDX-License-Identifier: MIT
// `jointbench solve SCENE.yaml [--solver NAME] [--tolerance T] [--elements N] [--json OUT]
// [--extrapolate] [--extrapolate-levels 2|3] [--vtk OUT.vtp] [--plot OUT.png|pdf]`, the solver
// flags of solve, critical and path (made from the solvers' option declarations,
// solvers/solver_options.h), and `jointbench solvers [--markdown]`.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench/cli/commands.h"
#include "bench/harness/data_files.h"
#include "bench/harness/python_process.h"
#include "bench/harness/solution_json.h"
#include "bench/harness/vtk_output.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "solvers/analyses/extrapolation.h"

namespace jb {

int& CommandStatus() {
  static int status = 0;
  return status;
}

void SolverFlags::Add(CLI::App* cmd) {
  cmd->add_option("--solver", solver, "solver name (see `jointbench solvers`)");
  for (const DeclaredOption& o : DeclaredOptions(kCommandLineScope)) {
    const OptionSpec& spec = o.spec;
    std::string solvers;
    for (const auto& n : o.solvers) solvers += (solvers.empty() ? "" : ", ") + n;
    const std::string help = spec.doc + " (" + (solvers.empty() ? "every solver" : solvers) +
                             "; default " + ToString(spec.default_value) + ")";
    const std::string name = spec.name;
    if (spec.type == OptionType::kBool) {
      cmd->add_flag_function(
          spec.FlagName(), [this, name](std::int64_t n) { given[name] = n > 0 ? "true" : "false"; },
          help);
      continue;
    }
    CLI::Option* flag = cmd->add_option_function<std::string>(
        spec.FlagName(), [this, name](const std::string& v) { given[name] = v; }, help);
    if (spec.type == OptionType::kChoice) {
      std::string choices;
      for (const auto& c : spec.choices) choices += (choices.empty() ? "" : "|") + c;
      flag->type_name(choices);
    } else {
      flag->type_name(spec.type == OptionType::kInt ? "INT" : "FLOAT");
    }
  }
}

SolverChoice ChooseSolver(const Scene& scene, const SolverFlags& f) {
  SolverChoice c;
  const int line = scene.solver ? scene.solver->line : 0;
  // Without a `solver:` block, newton-rtr: the one solver that converges on every scene of the
  // extremes suite with its default options (docs/extremes-table.md: 64 / 64), where
  // ceres-energy took 1800 iterations and 62 s on slender-1e10.yaml at N = 1024.
  c.name = scene.solver && !scene.solver->name.empty() ? scene.solver->name : kDefaultSolver;
  std::string where = "solver.name";
  if (!f.solver.empty()) c.name = f.solver, where = "--solver";
  const std::unique_ptr<Solver> solver = MakeSolver(c.name);
  if (!solver) {
    std::string names;
    for (const auto& n : SolverNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(scene.file, line, where,
                     "unknown solver '" + c.name + "', expected one of " + names);
  }
  const std::vector<OptionSpec> specs = solver->AllOptionSpecs();
  // The scene's options (checked against their specs by the reader), then the flags'.
  if (scene.solver)
    for (const auto& [name, value] : scene.solver->options.all()) {
      if (!FindSpec(specs, name)) {
        const auto it = scene.solver->option_lines.find(name);
        throw InputError(scene.file, it == scene.solver->option_lines.end() ? line : it->second,
                         "solver." + name,
                         NotAnOptionMessage(name, *solver) +
                             (where == "--solver" ? " (--solver " + c.name + ")" : ""));
      }
      c.options.Set(name, value);
    }
  const std::vector<DeclaredOption> flags = DeclaredOptions(kCommandLineScope);
  for (const auto& given : f.given) {
    // Not a structured binding: clang before 16 cannot capture one in the lambda below.
    const std::string& name = given.first;
    const std::string& text = given.second;
    const auto d = std::find_if(flags.begin(), flags.end(),
                                [&](const DeclaredOption& o) { return o.spec.name == name; });
    if (d == flags.end())
      throw InputError(scene.file, 0, name, "not a solver option (see `jointbench solvers`)");
    OptionValue value;
    std::string error;
    if (!d->spec.Parse(text, &value, &error))
      throw InputError(scene.file, 0, d->spec.FlagName(), error);
    if (!FindSpec(specs, name))
      throw InputError(scene.file, 0, d->spec.FlagName(), NotAnOptionMessage(name, *solver));
    c.options.Set(name, value);
  }
  std::string error;
  if (!solver->CheckOptions(c.options, &error)) throw InputError(scene.file, line, "solver", error);
  return c;
}

namespace {

// One option of the listing: "trust_region: choice lm | dogleg, default lm" and its doc.
std::string ListedOption(const OptionSpec& s, const std::string& scopes) {
  return "    " + s.name + ": " + ToString(s.type) + " " + s.Allowed() + ", default " +
         ToString(s.default_value) + scopes + "\n        " + s.doc + "\n";
}

std::string Scopes(unsigned scopes) {
  if (scopes == kEveryScope) return "";
  std::string s;
  if (scopes & kSceneScope) s += "scene";
  if (scopes & kSuiteScope) s += std::string(s.empty() ? "" : ", ") + "suite";
  if (scopes & kCommandLineScope) s += std::string(s.empty() ? "" : ", ") + "command line";
  return s;
}

std::string MarkdownCell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string OptionsMarkdown() {
  std::string md =
      "| option | flag | type | values | default | where | solvers | doc |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const DeclaredOption& o : DeclaredOptions()) {
    const OptionSpec& s = o.spec;
    std::string solvers;
    for (const auto& n : o.solvers) solvers += (solvers.empty() ? "" : ", ") + ("`" + n + "`");
    const std::string where = Scopes(s.scopes);
    md += "| `" + s.name + "` | " +
          (s.scopes & kCommandLineScope ? "`" + s.FlagName() + "`" : std::string("")) + " | " +
          ToString(s.type) + " | " + MarkdownCell(s.Allowed()) + " | `" +
          ToString(s.default_value) + "` | " + (where.empty() ? "all" : where) + " | " +
          (solvers.empty() ? "all" : solvers) + " | " + MarkdownCell(s.doc) + " |\n";
  }
  return md;
}

}  // namespace

std::string SolversListing(bool markdown) {
  if (markdown) return OptionsMarkdown();
  std::ostringstream os;
  for (const auto& name : SolverNames()) {
    const auto solver = MakeSolver(name);
    const SolverCaps caps = solver->Caps();
    os << name << "\n    " << solver->Description() << "\n    default caps: " << caps.max_iterations
       << " iterations, " << caps.max_seconds << " s\n";
    for (const OptionSpec& s : solver->OptionSpecs()) os << ListedOption(s, "");
  }
  // Lines that are not a solver's name start with a "word:" (paper/scene_figures.py reads the
  // names as the other unindented lines).
  os << "options: of every solver\n";
  for (const OptionSpec& s : CommonOptionSpecs()) {
    const std::string scopes = Scopes(s.scopes);
    os << ListedOption(s, scopes.empty() ? "" : " (" + scopes + " only)");
  }
  os << "names: an option NAME is the key NAME of a scene's solver: block and of a suite's "
        "solver entry, the flag --NAME ('_' as '-') of solve, critical and path, and the Python "
        "keyword NAME; an option the chosen solver does not declare is an error\n"
     << "residual: the Newton correction |S^-1 K^-1 g|_max (positions / L, rad), "
        "solvers/measure/convergence.h\n";
  return os.str();
}

namespace {

struct SolveArgs {
  std::string scene_path, json_path, vtk_path, plot_path;
  int elements = 0;
  double load_factor = 1.0;
  bool extrapolate = false;
  int extrapolate_levels = 0;  // --extrapolate-levels (0: two when --extrapolate is given)
  SolverFlags flags;
};

// --vtk OUT.vtp and --plot OUT.png|pdf of the solved state. The plot is drawn by
// paper/plot_shape.py (JB_PYTHON or Debian's /usr/bin/python3, bench/harness/python_process.h) from
// the solution's JSON and the reference state's (the scene at load factor 0, drawn dashed). Returns
// false (with a message) if the plot could not be drawn.
bool WriteShapes(const SolveArgs& a, const Problem& problem, const VecX& x, const Report& report) {
  if (!a.vtk_path.empty()) WriteShapeVtp(a.vtk_path, problem, x);
  if (a.plot_path.empty()) return true;
  namespace fs = std::filesystem;
  char tmpl[] = "/tmp/jointbench-plot-XXXXXX";
  if (!mkdtemp(tmpl))
    throw InputError(a.plot_path, 0, "--plot", "cannot create a temporary folder");
  const std::string dir = tmpl;
  const Problem reference(problem.scene(), {problem.options().elements_override, 0.0, {}});
  WriteJsonFile(dir + "/solution.json", SolutionToJson(problem, x, report));
  WriteJsonFile(dir + "/reference.json", SolutionToJson(reference, reference.x_ref(), report));
  const int rc = RunPython(DataFile("paper/plot_shape.py"),
                           {dir + "/solution.json", dir + "/reference.json", a.plot_path});
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (rc != 0) {
    std::cerr << a.plot_path << ":0: key '--plot': paper/plot_shape.py failed (exit " << rc
              << ")\n";
    return false;
  }
  std::cerr << "wrote " << a.plot_path << "\n";
  return true;
}

// --extrapolate (--extrapolate-levels L): the solves at N, 2N (, 4N); the JSON is the finest
// solution plus "extrapolated", with solver's counts and wall_seconds the totals of every solve.
int RunExtrapolated(const SolveArgs& a, const Scene& scene, const SolverChoice& choice) {
  const auto solver = MakeSolver(choice.name);
  const int levels = a.extrapolate_levels ? a.extrapolate_levels : 2;
  const ExtrapolationResult r = SolveExtrapolated(scene, {a.elements, a.load_factor}, *solver,
                                                  choice.options, nullptr, levels);
  if (r.coarse().status == SolverStatus::kInvalidInput) {
    std::cerr << a.scene_path << ":" << (scene.solver ? scene.solver->line : 0)
              << ": key 'solver.name': " << r.coarse().message << "\n";
    return 2;
  }
  for (int i = 0; i < levels; ++i)
    std::cerr << (i ? std::to_string(1 << i) + "N: " : "N:  ") << r.reports[i].BriefReport()
              << "\n";
  std::cerr << "extrapolated (" << levels << " levels), error estimate " << r.error_estimate
            << "\n";
  const Problem fine(r.finest_scene, {0, a.load_factor});
  const Report report = r.Total();
  if (!a.json_path.empty()) {
    nlohmann::json j = SolutionToJson(fine, r.x_fine(), report);
    j["extrapolated"] = ExtrapolationToJson(r);
    WriteJsonFile(a.json_path, j);
  }
  if (!WriteShapes(a, fine, r.x_fine(), report)) return 2;
  return r.converged() ? 0 : 1;
}

int RunSolve(const SolveArgs& a) {
  try {
    const Scene scene = ReadSceneFile(a.scene_path);
    const SolverChoice choice = ChooseSolver(scene, a.flags);
    if (a.elements < 0)
      throw InputError(a.scene_path, 0, "--elements", "must be a positive integer");
    if (a.extrapolate || a.extrapolate_levels) return RunExtrapolated(a, scene, choice);
    Problem problem(scene, {a.elements, a.load_factor});
    VecX x = problem.x_ref();
    const Report report = MakeSolver(choice.name)->Solve(problem, choice.options, &x);
    if (report.status == SolverStatus::kInvalidInput) {
      std::cerr << a.scene_path << ":" << (scene.solver ? scene.solver->line : 0)
                << ": key 'solver.name': " << report.message << "\n";
      return 2;
    }
    std::cerr << report.BriefReport() << "\n";
    if (!a.json_path.empty()) WriteJsonFile(a.json_path, SolutionToJson(problem, x, report));
    if (!WriteShapes(a, problem, x, report)) return 2;
    return report.converged() ? 0 : 1;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // an output that cannot be written
    std::cerr << a.scene_path << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void RegisterSolveCommand(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "solve the equilibrium of a scene");
  cmd->add_option("scene", args->scene_path, "scene file (YAML, docs/scenes.md)")->required();
  cmd->add_option("--elements", args->elements, "override every beam's element count");
  cmd->add_option("--json", args->json_path, "write the solution as JSON");
  cmd->add_option("--vtk", args->vtk_path,
                  "write the solved shape as VTK XML PolyData (.vtp: centreline, directors, "
                  "strains and internal forces per element, joints; bench/harness/vtk_output.h)");
  cmd->add_option("--plot", args->plot_path,
                  "draw the solved shape (and the reference, dashed) to OUT.png or OUT.pdf "
                  "(paper/plot_shape.py, python3-matplotlib)");
  cmd->add_option("--load-factor", args->load_factor, "scale every load by this factor");
  cmd->add_flag("--extrapolate", args->extrapolate,
                "solve at N and 2N and add Richardson-extrapolated tips, directors, joint "
                "coordinates and an error estimate to the JSON (solvers/analyses/extrapolation.h)");
  cmd->add_option("--extrapolate-levels", args->extrapolate_levels,
                  "Richardson levels: 2 (N, 2N: order 4, as --extrapolate) or 3 (N, 2N, 4N: "
                  "order 6)")
      ->check(CLI::IsMember({2, 3}));
  args->flags.Add(cmd);
  cmd->callback([args] { CommandStatus() = RunSolve(*args); });
}

void RegisterSolversCommand(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("solvers", "list the solvers and their options");
  cmd->add_flag("--markdown", *markdown,
                "print the options as the Markdown table of docs/solvers.md");
  cmd->callback([markdown] {
    std::cout << SolversListing(*markdown);
    CommandStatus() = 0;
  });
}

}  // namespace jb
