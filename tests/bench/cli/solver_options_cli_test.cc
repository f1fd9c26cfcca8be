// SPDX-License-Identifier: MIT
// The solver options through the front ends, against the declarations (solvers/solver.h
// DeclaredOptions): every option of every solver round-trips from a scene's `solver:` block and
// from its flag into the options the solver gets (ChooseSolver), and through a suite entry;
// the binary takes each flag, lists each option in `jointbench solvers` and in `--help`, and
// rejects an option the chosen solver does not declare, or a bad value, with FILE:LINE: key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <variant>

#include "bench/cli/commands.h"
#include "bench/harness/suite.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"

namespace jb {
namespace {

struct CliRun {
  int status;
  std::string out, err;
};

CliRun Jb(const std::string& args) {
  const std::string base = ::testing::TempDir() + "jb_options_cli_" + std::to_string(::getpid());
  const int rc = std::system(
      (std::string(JB_BINARY) + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  auto read = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    std::remove(p.c_str());
    return ss.str();
  };
  return {WEXITSTATUS(rc), read(base + ".out"), read(base + ".err")};
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

const char kBeam[] =
    "name: one\n"
    "beams:\n"
    "  - {id: b1, length: 1, elements: 2, section: {EA: 1.0e3, GA: 1.0e3, EI: 1, GJ: 1}}\n"
    "loads:\n"
    "  - {type: tip_force, beam: b1, value: [0, -0.1, 0]}\n";  // `solver:` on line 6

// A value of the option other than its default (the front ends must carry it, not the default).
OptionValue OtherValue(const OptionSpec& s) {
  switch (s.type) {
    case OptionType::kChoice:
      return s.choices.back();
    case OptionType::kBool:
      return !std::get<bool>(s.default_value);
    case OptionType::kInt:
      return std::get<int>(s.default_value) + 1;
    case OptionType::kDouble: {
      const double d = std::get<double>(s.default_value);
      return d == 0 ? 0.5 : 2 * d;  // written exactly by ToString (%g)
    }
  }
  return false;
}

nlohmann::json Json(const OptionValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

TEST(SolverOptionsCli, EveryOptionRoundTripsThroughSceneFlagAndSuite) {
  for (const DeclaredOption& d : DeclaredOptions()) {
    const OptionSpec& s = d.spec;
    const std::string solver = d.solvers.empty() ? "newton-rtr" : d.solvers.front();
    const OptionValue v = OtherValue(s);
    SCOPED_TRACE(s.name + " = " + ToString(v) + " for " + solver);
    const std::string block =
        "solver: {name: " + solver + ", " + s.name + ": " + ToString(v) + "}\n";
    if (s.scopes & kSceneScope) {
      const Scene scene = ReadSceneString(kBeam + block, "scene.yaml");
      EXPECT_EQ(ChooseSolver(scene, SolverFlags{}).options.Get(s.name), v);
    }
    if (s.scopes & kCommandLineScope) {
      const Scene scene = ReadSceneString(kBeam, "scene.yaml");
      SolverFlags f;
      f.solver = solver;
      f.given[s.name] = ToString(v);
      const SolverChoice c = ChooseSolver(scene, f);
      EXPECT_EQ(c.options.Get(s.name), v);
      EXPECT_EQ(c.name, solver);
    }
    if (s.scopes & kSuiteScope) {
      const Suite suite = ReadSuiteString(
          "name: s\ncases: [euler-column]\nsolvers: [{name: " + solver + ", " + s.name + ": " +
              ToString(v) + "}]\nmeshes: [8]\ntolerances: [1.0e-6]\n",
          "suite.yaml");
      EXPECT_EQ(suite.solvers[0].options.Get(s.name), v);
      EXPECT_EQ(suite.ToJson()["solvers"][0][s.name], Json(v));
    }
  }
}

TEST(SolverOptionsCli, SuiteLabelsAndJsonKeepTheirForm) {
  const Suite s = ReadSuiteString(
      "name: s\ncases: [euler-column]\nsolvers:\n  - {name: ceres-energy, trust_region: dogleg}\n"
      "  - {name: gradient-flow-h1, integrator: explicit, metric: stiffness}\n"
      "  - {name: ceres-energy, linear_solver: dense-qr}\n  - newton-rtr\n"
      "meshes: [8]\ntolerances: [1.0e-6]\n",
      "suite.yaml");
  EXPECT_EQ(s.solvers[0].label, "ceres-energy-dogleg");
  EXPECT_EQ(s.solvers[1].label, "gradient-flow-h1-explicit-stiffness");
  EXPECT_EQ(s.solvers[2].label, "ceres-energy");
  const nlohmann::json j = s.ToJson()["solvers"];
  // Every entry keeps every key of before, an option its solver does not have at its default.
  for (const char* k :
       {"name", "label", "trust_region", "linear_solver", "integrator", "metric", "max_iterations",
        "max_seconds", "max_elements", "extrapolate", "kinematics"})
    for (const auto& e : j) EXPECT_TRUE(e.contains(k)) << k;
  EXPECT_EQ(j[0]["trust_region"], "dogleg");
  EXPECT_EQ(j[1]["metric"], "stiffness");
  EXPECT_EQ(j[3]["trust_region"], "lm");
  EXPECT_EQ(j[3]["metric"], "report");
  EXPECT_EQ(j[3]["max_seconds"], 30.0);
}

TEST(SolverOptionsCli, SuiteEntryRejectsAnotherSolversOption) {
  try {
    ReadSuiteString(
        "name: s\ncases: [euler-column]\nsolvers:\n  - {name: newton-rtr, trust_region: dogleg}\n"
        "meshes: [8]\ntolerances: [1.0e-6]\n",
        "suite.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "suite.yaml:4: key 'solvers[0].trust_region': trust_region is not an option of "
              "newton-rtr (its options: tolerance, max_iterations, max_seconds, trajectory, "
              "verbose, escape_saddles); trust_region is an option of ceres-energy, "
              "ceres-equilibrium");
  }
}

TEST(SolverOptionsCli, BinaryTakesListsAndChecksTheOptions) {
  const CliRun list = Jb("solvers");
  ASSERT_EQ(list.status, 0);
  const CliRun help = Jb("solve --help");
  for (const DeclaredOption& d : DeclaredOptions()) {
    EXPECT_NE(list.out.find("    " + d.spec.name + ": " + ToString(d.spec.type) + " " +
                            d.spec.Allowed() + ", default " + ToString(d.spec.default_value)),
              std::string::npos)
        << d.spec.name << "\n"
        << list.out;
    EXPECT_NE(list.out.find("        " + d.spec.doc + "\n"), std::string::npos) << d.spec.name;
    if (d.spec.scopes & kCommandLineScope)
      EXPECT_NE(help.out.find(d.spec.FlagName()), std::string::npos) << d.spec.name;
  }
  for (const char* command : {"critical", "path"})
    for (const char* flag :
         {"--solver", "--tolerance", "--max-iterations", "--trust-region", "--linear-solver",
          "--integrator", "--metric", "--trajectory", "--verbose"})
      EXPECT_NE(Jb(std::string(command) + " --help").out.find(flag), std::string::npos) << flag;
  const CliRun md = Jb("solvers --markdown");
  EXPECT_EQ(md.status, 0);
  EXPECT_EQ(md.out, SolversListing(true));

  const std::string scene = WriteFile("beam.yaml", kBeam);
  const std::string json = ::testing::TempDir() + std::to_string(::getpid()) + "_solve.json";
  const CliRun ok = Jb("solve " + scene +
                       " --solver ceres-energy --trust-region dogleg "
                       "--linear-solver dense-qr --max-seconds 60 --json " +
                       json);
  EXPECT_EQ(ok.status, 0) << ok.err;
  std::ifstream in(json);
  EXPECT_EQ(nlohmann::json::parse(in)["solver"]["name"], "ceres-energy");
  std::remove(json.c_str());

  // The flag of another solver's option: an error naming the solver, its options and who has it.
  const CliRun metric = Jb("solve " + scene + " --metric stiffness");
  EXPECT_EQ(metric.status, 2);
  EXPECT_NE(metric.err.find(scene + ":0: key '--metric': metric is not an option of newton-rtr "
                                    "(its options: tolerance, max_iterations, max_seconds, "
                                    "trajectory, verbose, escape_saddles); metric is an option of "
                                    "gradient-flow-h1"),
            std::string::npos)
      << metric.err;
  const CliRun bad = Jb("solve " + scene + " --solver ceres-energy --linear-solver qr");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("key '--linear-solver': linear_solver must be auto, dense-qr or "
                         "sparse-cholesky, not 'qr'"),
            std::string::npos)
      << bad.err;
  const CliRun tol = Jb("solve " + scene + " --tolerance 0");
  EXPECT_EQ(tol.status, 2);
  EXPECT_NE(tol.err.find("key '--tolerance': tolerance must be a number > 0, not '0'"),
            std::string::npos)
      << tol.err;

  // The scene's block: its option of another solver at its key's line; a bad value at its own.
  const std::string other = WriteFile(
      "other.yaml", std::string(kBeam) + "solver:\n  name: newton-rtr\n  integrator: explicit\n");
  const CliRun o = Jb("solve " + other);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find(other + ":8: key 'solver.integrator': integrator is not an option of "
                               "newton-rtr"),
            std::string::npos)
      << o.err;
  // With --solver gradient-flow-h1 the block's integrator is an option of the solver chosen.
  const CliRun h1 = Jb("solve " + other + " --solver gradient-flow-h1 --tolerance 1e-6");
  EXPECT_NE(h1.status, 2) << h1.err;
  const std::string value = WriteFile(
      "value.yaml", std::string(kBeam) + "solver: {name: ceres-energy, trust_region: lm2}\n");
  const CliRun v = Jb("solve " + value);
  EXPECT_EQ(v.status, 2);
  EXPECT_NE(v.err.find(value + ":6: key 'solver.trust_region': got 'lm2', expected one of lm, "
                               "dogleg"),
            std::string::npos)
      << v.err;
  const std::string typo = WriteFile(
      "typo.yaml", std::string(kBeam) + "solver: {name: ceres-energy, trust_regoin: lm}\n");
  const CliRun t = Jb("solve " + typo);
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find(typo + ":6: key 'solver.trust_regoin': unknown key (did you mean "
                              "'trust_region'?)"),
            std::string::npos)
      << t.err;
  for (const std::string& p : {scene, other, value, typo}) std::remove(p.c_str());
}

TEST(SolverOptionsCli, SuiteRunRecordsTheEntriesOptions) {
  const std::string suite =
      WriteFile("suite.yaml",
                "name: opts\ncases: [euler-column]\nsolvers:\n  - {name: ceres-energy, "
                "trust_region: dogleg}\n"
                "  - {name: gradient-flow-h1, metric: stiffness, max_iterations: 200}\n"
                "meshes: [4]\ntolerances: [1.0e-6]\n");
  const std::string out = ::testing::TempDir() + std::to_string(::getpid()) + "_suite_out";
  const CliRun r = Jb("run " + suite + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out + "/run.json");
  const nlohmann::json j = nlohmann::json::parse(in)["suite"]["solvers"];
  EXPECT_EQ(j[0]["label"], "ceres-energy-dogleg");
  EXPECT_EQ(j[0]["trust_region"], "dogleg");
  EXPECT_EQ(j[1]["label"], "gradient-flow-h1-stiffness");
  EXPECT_EQ(j[1]["metric"], "stiffness");
  EXPECT_EQ(j[1]["max_iterations"], 200);
  std::ifstream csv(out + "/runs.csv");
  std::stringstream rows;
  rows << csv.rdbuf();
  EXPECT_NE(rows.str().find("ceres-energy-dogleg"), std::string::npos);
  EXPECT_NE(rows.str().find("gradient-flow-h1-stiffness"), std::string::npos);
  std::remove(suite.c_str());
}

}  // namespace
}  // namespace jb
