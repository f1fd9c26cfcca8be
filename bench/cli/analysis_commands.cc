// SPDX-License-Identifier: MIT
// `jointbench critical SCENE [--elements N] [--json OUT]` and
// `jointbench path SCENE --to LAMBDA --steps K [--csv OUT] [--imperfection EPS]` (with --csv OUT,
// the metadata OUT.json beside it).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "bench/cli/commands.h"
#include "bench/harness/build_info.h"
#include "bench/harness/solution_json.h"
#include "bench/harness/vtk_output.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "solvers/analyses/buckling.h"
#include "solvers/analyses/continuation.h"

namespace jb {
namespace {

struct CriticalArgs {
  std::string scene_path, json_path;
  int elements = 0;
  SolverFlags flags;
};

int RunCritical(const CriticalArgs& a) {
  try {
    const Scene scene = ReadSceneFile(a.scene_path);
    const SolverChoice c = ChooseSolver(scene, a.flags);
    BucklingOptions bo;
    bo.elements_override = a.elements;
    const BucklingResult r = FindCriticalLoad(scene, *MakeSolver(c.name), c.options, bo);
    if (r.found)
      std::cerr << "critical load factor " << r.lambda_cr << " (linearised estimate "
                << r.linear_estimate << ", " << r.evaluations << " equilibria"
                << (r.message.empty() ? "" : "; " + r.message) << ")\n";
    else
      std::cerr << "no critical load found: " << r.message << "\n";
    if (!a.json_path.empty()) {
      nlohmann::json j = BucklingToJson(scene, bo, r);
      j["provenance"] = Provenance();
      WriteJsonFile(a.json_path, j);
    }
    return r.found ? 0 : 1;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}

struct PathArgs {
  std::string scene_path, csv_path, vtk_dir;
  PathOptions path;
  SolverFlags flags;
};

int RunPath(const PathArgs& a) {
  try {
    const Scene scene = ReadSceneFile(a.scene_path);
    const SolverChoice c = ChooseSolver(scene, a.flags);
    if (a.path.steps <= 0) throw InputError(a.scene_path, 0, "--steps", "must be >= 1");
    // The rows go to OUT.partial as they come (a long path keeps what it computed if it is
    // stopped), which is renamed to OUT at the end: OUT itself is never a partial file.
    std::unique_ptr<std::ofstream> file;
    const std::string partial = a.csv_path + ".partial";
    if (!a.csv_path.empty()) {
      file = std::make_unique<std::ofstream>(partial);
      if (!*file) throw InputError(a.csv_path, 0, "--csv", "cannot be written");
    }
    std::ostream& out = file ? *file : std::cout;
    // --vtk DIR: DIR/step-KKKK.vtp per point and DIR/path.pvd (timestep = lambda), the
    // collection rewritten after every point so that a stopped path leaves a valid one.
    std::unique_ptr<Problem> shapes;
    std::vector<std::pair<std::string, double>> pvd;
    if (!a.vtk_dir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(a.vtk_dir, ec);
      if (ec) throw InputError(a.vtk_dir, 0, "--vtk", "cannot create the folder: " + ec.message());
      shapes = std::make_unique<Problem>(scene, AssemblyOptions{a.path.elements_override, 1.0, {}});
    }
    out << PathCsvHeader(scene) << "\n" << std::flush;
    const auto path =
        FollowPath(scene, *MakeSolver(c.name), c.options, a.path, [&](const PathPoint& p) {
          out << PathCsvRow(p) << "\n" << std::flush;  // row by row
          if (shapes) {
            char name[32];
            std::snprintf(name, sizeof name, "step-%04d.vtp", p.step);
            WriteShapeVtp(a.vtk_dir + "/" + name, *shapes, p.x);
            pvd.push_back({name, p.lambda});
            WritePvd(a.vtk_dir + "/path.pvd", pvd);
          }
          std::cerr << "step " << p.step << "/" << a.path.steps << "  lambda " << p.lambda << "  "
                    << ToString(p.report.status) << "\n";
        });
    const bool complete =
        !path.empty() && path.back().report.converged() && int(path.size()) == a.path.steps;
    if (file) {
      file->close();
      std::filesystem::rename(partial, a.csv_path);
      // OUT.json: what the rows of OUT are and which binary computed them.
      WriteJsonFile(a.csv_path + ".json",
                    {{"format_version", 1},
                     {"scene", scene.name},
                     {"file", scene.file},
                     {"solver", c.name},
                     {"to", a.path.lambda_end},
                     {"steps", a.path.steps},
                     {"elements", a.path.elements_override},
                     {"imperfection", a.path.imperfection},
                     {"points", path.size()},
                     {"complete", complete},
                     {"csv", std::filesystem::path(a.csv_path).filename().string()},
                     {"provenance", Provenance()}});
    }
    return complete ? 0 : 1;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void RegisterAnalysisCommands(CLI::App& app) {
  auto ca = std::make_shared<CriticalArgs>();
  CLI::App* crit = app.add_subcommand("critical", "critical load factor and buckling mode");
  crit->add_option("scene", ca->scene_path, "scene file")->required();
  crit->add_option("--elements", ca->elements, "override every beam's element count");
  crit->add_option("--json", ca->json_path, "write {critical_load_factor, mode, ...}");
  ca->flags.Add(crit);
  crit->callback([ca] { CommandStatus() = RunCritical(*ca); });

  auto pa = std::make_shared<PathArgs>();
  CLI::App* path = app.add_subcommand("path", "load stepping from 0 to --to");
  path->add_option("scene", pa->scene_path, "scene file")->required();
  path->add_option("--to", pa->path.lambda_end, "final load factor")->required();
  path->add_option("--steps", pa->path.steps, "number of equal load steps")->required();
  path->add_option("--csv", pa->csv_path,
                   "CSV output (default: standard output); with OUT, also OUT.json: the scene, "
                   "solver, steps and provenance");
  path->add_option("--vtk", pa->vtk_dir,
                   "write DIR/step-KKKK.vtp per step and DIR/path.pvd (ParaView collection, "
                   "time = load factor)");
  path->add_option("--elements", pa->path.elements_override, "override every beam's count");
  path->add_option(
      "--imperfection", pa->path.imperfection,
      "add dead nodal forces along the linearised buckling mode, of total size EPS * F_s "
      "(F_s the scene's load scale), scaled with the load factor");
  pa->flags.Add(path);
  path->callback([pa] { CommandStatus() = RunPath(*pa); });
}

}  // namespace jb
