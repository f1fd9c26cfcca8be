// SPDX-License-Identifier: MIT
// `jointbench solve SCENE.yaml [--solver NAME] [--tolerance T] [--elements N] [--json OUT]
// [--extrapolate] [--vtk OUT.vtp] [--plot OUT.png|pdf]`.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bench/cli/commands.h"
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
  cmd->add_option("--tolerance", tolerance, "relative equilibrium residual to reach");
  cmd->add_option("--max-iterations", max_iterations, "iteration cap");
  cmd->add_option("--trust-region", trust_region, "ceres-*: lm | dogleg");
  cmd->add_option("--linear-solver", linear_solver, "ceres-*: auto | dense-qr | sparse-cholesky");
  cmd->add_option("--integrator", integrator,
                  "gradient-flow-*: implicit (linearly implicit Euler, default) | explicit");
  cmd->add_option("--metric", metric, "gradient-flow-h1: report (the norm (24), default) | stiffness");
  cmd->add_flag("--verbose", verbose, "print the residual at every iteration on stderr");
  cmd->add_flag("--trajectory", trajectory, "record residual and energy per iteration");
}

SolverChoice ChooseSolver(const Scene& scene, const SolverFlags& f) {
  SolverChoice c;
  const int line = scene.solver ? scene.solver->line : 0;
  // Without a `solver:` block, newton-rtr: the one solver that converges on every scene of the
  // extremes suite with its default options (docs/extremes-table.md: 64 / 64), where
  // ceres-energy took 1800 iterations and 62 s on slender-1e10.yaml at N = 1024.
  c.name = scene.solver && !scene.solver->name.empty() ? scene.solver->name : kDefaultSolver;
  if (scene.solver) {
    if (scene.solver->tolerance) c.options.tolerance = *scene.solver->tolerance;
    if (scene.solver->max_iterations) c.options.max_iterations = *scene.solver->max_iterations;
    if (scene.solver->trust_region) c.options.trust_region = *scene.solver->trust_region;
    if (scene.solver->linear_solver) c.options.linear_solver = *scene.solver->linear_solver;
    if (scene.solver->integrator) c.options.integrator = *scene.solver->integrator;
    if (scene.solver->metric) c.options.metric = *scene.solver->metric;
  }
  std::string where = "solver.name";
  if (!f.solver.empty()) c.name = f.solver, where = "--solver";
  if (f.tolerance != 0) c.options.tolerance = f.tolerance;
  if (f.max_iterations != 0) c.options.max_iterations = f.max_iterations;
  if (!f.trust_region.empty()) c.options.trust_region = f.trust_region;
  if (!f.linear_solver.empty()) c.options.linear_solver = f.linear_solver;
  if (!f.integrator.empty()) c.options.integrator = f.integrator;
  if (!f.metric.empty()) c.options.metric = f.metric;
  c.options.verbose = f.verbose;
  c.options.record_trajectory = f.trajectory;
  if (!MakeSolver(c.name)) {
    std::string names;
    for (const auto& n : SolverNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(scene.file, line, where,
                     "unknown solver '" + c.name + "', expected one of " + names);
  }
  std::string error;
  if (!c.options.IsValid(&error)) throw InputError(scene.file, line, "solver", error);
  if (c.options.metric == "stiffness" && c.name != "gradient-flow-h1")
    throw InputError(scene.file, line, "metric",
                     "the stiffness metric is an option of gradient-flow-h1, not of " + c.name);
  return c;
}

namespace {

struct SolveArgs {
  std::string scene_path, json_path, vtk_path, plot_path;
  int elements = 0;
  double load_factor = 1.0;
  bool extrapolate = false;
  SolverFlags flags;
};

// --vtk OUT.vtp and --plot OUT.png|pdf of the solved state. The plot is drawn by
// paper/plot_shape.py (Debian's /usr/bin/python3 with python3-matplotlib) from the solution's
// JSON and the reference state's (the scene at load factor 0, drawn dashed). Returns false
// (with a message) if the plot could not be drawn.
bool WriteShapes(const SolveArgs& a, const Problem& problem, const VecX& x, const Report& report) {
  if (!a.vtk_path.empty()) WriteShapeVtp(a.vtk_path, problem, x);
  if (a.plot_path.empty()) return true;
  namespace fs = std::filesystem;
  char tmpl[] = "/tmp/jointbench-plot-XXXXXX";
  if (!mkdtemp(tmpl)) throw InputError(a.plot_path, 0, "--plot", "cannot create a temporary folder");
  const std::string dir = tmpl;
  const Problem reference(problem.scene(), {problem.options().elements_override, 0.0, {}});
  WriteJsonFile(dir + "/solution.json", SolutionToJson(problem, x, report));
  WriteJsonFile(dir + "/reference.json", SolutionToJson(reference, reference.x_ref(), report));
  const std::string cmd = std::string("/usr/bin/python3 '") + JB_SOURCE_DIR +
                          "/paper/plot_shape.py' '" + dir + "/solution.json' '" + dir +
                          "/reference.json' '" + a.plot_path + "'";
  const int rc = std::system(cmd.c_str());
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

// --extrapolate: the solves at N and 2N; the JSON is the 2N solution plus "extrapolated", with
// solver.wall_seconds the total.
int RunExtrapolated(const SolveArgs& a, const Scene& scene, const SolverChoice& choice) {
  const auto solver = MakeSolver(choice.name);
  const ExtrapolationResult r =
      SolveExtrapolated(scene, {a.elements, a.load_factor}, *solver, choice.options);
  if (r.coarse.status == SolverStatus::kInvalidInput) {
    std::cerr << a.scene_path << ":" << (scene.solver ? scene.solver->line : 0)
              << ": key 'solver.name': " << r.coarse.message << "\n";
    return 2;
  }
  std::cerr << "N:  " << r.coarse.BriefReport() << "\n2N: " << r.fine.BriefReport()
            << "\nextrapolated, error estimate " << r.error_estimate << "\n";
  const Problem fine(RefinedScene(scene, a.elements), {0, a.load_factor});
  Report report = r.fine;
  report.wall_seconds = r.wall_seconds;
  report.cpu_seconds += r.coarse.cpu_seconds;
  if (!a.json_path.empty()) {
    nlohmann::json j = SolutionToJson(fine, r.x_fine, report);
    j["extrapolated"] = ExtrapolationToJson(r);
    WriteJsonFile(a.json_path, j);
  }
  if (!WriteShapes(a, fine, r.x_fine, report)) return 2;
  return r.converged() ? 0 : 1;
}

int RunSolve(const SolveArgs& a) {
  try {
    const Scene scene = ReadSceneFile(a.scene_path);
    const SolverChoice choice = ChooseSolver(scene, a.flags);
    if (a.elements < 0)
      throw InputError(a.scene_path, 0, "--elements", "must be a positive integer");
    if (a.extrapolate) return RunExtrapolated(a, scene, choice);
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
  cmd->add_option("scene", args->scene_path, "scene file (YAML, DESIGN.md §5)")->required();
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
  args->flags.Add(cmd);
  cmd->callback([args] { CommandStatus() = RunSolve(*args); });
}

void RegisterSolversCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("solvers", "list the solvers and their options");
  cmd->callback([] {
    for (const auto& name : SolverNames()) {
      const auto solver = MakeSolver(name);
      const SolverCaps caps = solver->Caps();
      std::cout << name << "\n    " << solver->Description() << "\n    default caps: "
                << caps.max_iterations << " iterations, " << caps.max_seconds << " s\n";
    }
    std::cout << "residual: the Newton correction |S^-1 K^-1 g|_max (positions / L, rad), "
                 "solvers/measure/convergence.h\n"
              << "options: --tolerance T (default 1e-10), --max-iterations K (0: the solver's "
                 "default caps above), "
                 "--trust-region lm|dogleg, --linear-solver auto|dense-qr|sparse-cholesky "
                 "(ceres-*), --integrator implicit|explicit (gradient-flow-*, explicit: caps "
                 "2000000 iterations, 8 s for l2, 200000, 120 s for h1), --metric "
                 "report|stiffness (gradient-flow-h1), --trajectory, --verbose\n";
    CommandStatus() = 0;
  });
}

}  // namespace jb
