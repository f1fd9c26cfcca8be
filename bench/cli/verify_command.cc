// SPDX-License-Identifier: MIT
// `jointbench verify SCENE [--elements N1,N2,...] [--kinematics midpoint|helicoidal]
//  [--extrapolate] [--extrapolate-levels 2|3] [--amplitude A] [--json OUT] [--write-scene OUT.yaml]
//  [solver flags]`: the scene verified by a manufactured solution
// (bench/verify/manufactured.h, docs/cli.md#verify). Prints one line per mesh and the observed
// orders; exit 0 when every order is within 10 % of 2 (4 with --extrapolate, 6 with
// --extrapolate-levels 3), 1 otherwise, 2 for
// what cannot be manufactured or bad input.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>

#include "bench/cli/commands.h"
#include "bench/harness/solution_json.h"
#include "bench/verify/manufactured.h"
#include "bench/verify/manufactured_scene.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"

namespace jb {
namespace {

struct VerifyArgs {
  std::string scene_path, json_path, kinematics, write_scene;
  std::vector<int> elements;  // empty: DefaultVerifyMeshes
  double amplitude = 0;       // 0: from the scene's loads
  bool extrapolate = false;
  int extrapolate_levels = 0;  // 0: two when --extrapolate is given
  SolverFlags flags;
};

int RunVerify(const VerifyArgs& a) {
  try {
    Scene scene = ReadSceneFile(a.scene_path);
    if (a.kinematics == "helicoidal") scene.kinematics = Kinematics::kHelicoidal;
    if (a.kinematics == "midpoint") scene.kinematics = Kinematics::kMidpoint;
    const SolverChoice c = ChooseSolver(scene, a.flags);
    const int levels = a.extrapolate_levels ? a.extrapolate_levels : a.extrapolate ? 2 : 0;
    const std::vector<int> elements = a.elements.empty() ? DefaultVerifyMeshes(levels) : a.elements;
    if (elements.size() < 2 ||
        !std::is_sorted(elements.begin(), elements.end(), [](int x, int y) { return x <= y; }))
      throw InputError(a.scene_path, 0, "--elements",
                       "at least two meshes, in increasing order, expected e.g. 8,16,32,64");
    VerifyOptions o;
    o.elements = elements;
    o.amplitude = a.amplitude;
    o.extrapolate_levels = levels;
    const VerifyResult r = Verify(scene, *MakeSolver(c.name), c.options, o);
    std::printf("%-8s %-14s %-14s %-14s %s\n", "N", "position/L", "rotation", "joints",
                "solver (the finest mesh's, extrapolated)");
    for (const VerifyLevel& lv : r.levels) {
      char joints[32] = "-";
      if (r.has_joints) std::snprintf(joints, sizeof joints, "%.4e", lv.joint_error);
      std::printf("%-8d %-14.4e %-14.4e %-14s %s\n", lv.elements, lv.position_error,
                  lv.rotation_error, joints, lv.report.BriefReport().c_str());
    }
    std::printf("orders (last two meshes%s): position %.3f, rotation %.3f",
                r.order_meshes > 0 ? " above 10 x tolerance" : "", r.order_position,
                r.order_rotation);
    if (r.has_joints && r.joints_exact)
      std::printf(r.joints_resolved_tighter
                      ? ", joints exact (their errors were the solves': they fell solved 100 "
                        "times tighter)"
                      : ", joints exact (rounding)");
    if (r.has_joints && !r.joints_exact) std::printf(", joints %.3f", r.order_joints);
    std::printf(" (expected %g; amplitude %g, %s): %s%s\n", r.expected_order, r.amplitude,
                r.amplitude_source.c_str(), r.passed ? "passed" : "FAILED",
                r.message.empty() ? "" : ("; " + r.message).c_str());
    for (size_t k = 0; k < r.joint_wrench_scales.size(); ++k)
      if (r.joint_wrench_scales[k] < 1)
        std::printf("joint %zu: the wrench its child transmits scaled by %.3g (a soft joint)\n", k,
                    r.joint_wrench_scales[k]);
    if (!r.support_coordinates.empty() && r.support_wrench_scale < 1)
      std::printf("support: the wrench the first beam transmits scaled by %.3g (a soft joint)\n",
                  r.support_wrench_scale);
    if (!a.json_path.empty()) WriteJsonFile(a.json_path, VerifyToJson(scene, c.name, r));
    if (!a.write_scene.empty()) {
      WriteManufacturedScene(scene, r, elements.back(), a.write_scene);
      std::printf(
          "manufactured problem on %d elements per beam: %s (density fit residual "
          "%.1e)\n",
          elements.back(), a.write_scene.c_str(), r.density_fit_error);
    }
    return r.passed ? 0 : 1;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // an output that cannot be written
    std::cerr << "jointbench verify: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void RegisterVerifyCommand(CLI::App& app) {
  auto va = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify", "verify a scene by a manufactured solution: errors and orders on a mesh sequence");
  cmd->add_option("scene", va->scene_path, "scene file")->required();
  cmd->add_option(
         "--elements", va->elements,
         "meshes, elements per beam (default 8,16,32,64; 2,4,8,16 with --extrapolate-levels 3)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_option("--write-scene", va->write_scene,
                  "write the manufactured problem on the finest mesh as a scene file that "
                  "`solve` reproduces")
      ->type_name("OUT.yaml");
  cmd->add_option("--kinematics", va->kinematics, "override the scene's kinematics")
      ->check(CLI::IsMember({"midpoint", "helicoidal"}));
  cmd->add_option("--amplitude", va->amplitude,
                  "size of the manufactured bending, rad (strains scale with it; default: the "
                  "bending the scene's own loads induce, clamped to [0.15, 0.3])")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--extrapolate", va->extrapolate,
                "Richardson-extrapolate N and 2N at every level (expected order 4)");
  cmd->add_option("--extrapolate-levels", va->extrapolate_levels,
                  "Richardson levels at every mesh: 2 (as --extrapolate) or 3 (N, 2N, 4N: "
                  "expected order 6)")
      ->check(CLI::IsMember({2, 3}));
  cmd->add_option("--json", va->json_path,
                  "write {scene, solver, kinematics, levels, orders, passed, ...}");
  va->flags.Add(cmd);
  cmd->callback([va] { CommandStatus() = RunVerify(*va); });
}

}  // namespace jb
