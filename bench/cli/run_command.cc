// SPDX-License-Identifier: MIT
// `jointbench run [SUITE.yaml] [--out DIR] [--resume [DIR]] [--jobs K] [--quick] [--shard i/n]`,
// `jointbench summary DIR` (DIR/summary.txt and summary.json from DIR/runs.csv),
// `jointbench figures DIR` and `jointbench cases` (the registered analytic cases).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "bench/cases/analytic_case.h"
#include "bench/cli/commands.h"
#include "bench/harness/data_files.h"
#include "bench/harness/python_process.h"
#include "bench/harness/runner.h"
#include "bench/harness/summary.h"
#include "models/scene/scene_error.h"

namespace jb {
namespace {

struct RunArgs {
  std::string suite_path, out_dir = "results/run", resume_dir, shard;
  bool quick = false, resume = false, vtk = false;
  int jobs = 1;
  std::string command_line;
};

void ParseShard(const std::string& s, RunnerOptions* o) {
  int i = -1, n = -1;
  char slash = 0;
  if (std::sscanf(s.c_str(), "%d%c%d", &i, &slash, &n) != 3 || slash != '/' || n < 1 || i < 0 ||
      i >= n)
    throw InputError("<command line>", 0, "--shard",
                     "got '" + s + "', expected i/n with 0 <= i < n, e.g. 0/4");
  o->shard_index = i;
  o->shard_count = n;
}

int RunRun(const RunArgs& a) {
  try {
    if (a.quick && !a.suite_path.empty())
      throw InputError("<command line>", 0, "--quick", "give a suite file or --quick, not both");
    const Suite suite = a.quick                ? QuickSuite()
                        : a.suite_path.empty() ? DefaultSuite()
                                               : ReadSuiteFile(a.suite_path);
    RunnerOptions o;
    o.out_dir = a.resume && !a.resume_dir.empty() ? a.resume_dir : a.out_dir;
    o.resume = a.resume;
    if (a.jobs < 1) throw InputError("<command line>", 0, "--jobs", "expected K >= 1");
    o.jobs = a.jobs;
    if (!a.shard.empty()) ParseShard(a.shard, &o);
    o.command_line = a.command_line;
    o.vtk = a.vtk;
    std::cerr << "suite '" << suite.name << "': " << ExpandSuite(suite).size() << " runs -> "
              << o.out_dir << "/runs.csv\n";
    const RunnerResult r = RunSuite(suite, o);  // writes DIR/summary.txt and summary.json too
    std::cout << SummaryTable(r.rows);
    std::cerr << r.executed << " runs executed, " << r.skipped << " resumed"
              << (r.interrupted ? ", interrupted: resume with --resume " + o.out_dir : "") << "\n";
    return r.interrupted ? 130 : 0;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jointbench run: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void RegisterRunCommand(CLI::App& app, const std::string& command_line) {
  auto a = std::make_shared<RunArgs>();
  a->command_line = command_line;
  CLI::App* cmd = app.add_subcommand("run", "run a benchmark suite (default: the built-in one)");
  cmd->add_option("suite", a->suite_path, "suite file (YAML); none: the default suite");
  cmd->add_option("--out", a->out_dir,
                  "results folder (runs.csv, run.json, summary.txt, summary.json)");
  cmd->add_option("--resume", a->resume_dir,
                  "skip the runs already in DIR/runs.csv (DIR: the value, else --out)")
      ->expected(0, 1)
      ->each([a](const std::string&) { a->resume = true; });
  cmd->add_option("--jobs", a->jobs, "runs at a time");
  cmd->add_flag("--quick", a->quick, "the small CI suite (under 2 minutes)");
  cmd->add_option("--shard", a->shard, "run the slice i/n of the suite (runs with index % n == i)");
  cmd->add_flag(
      "--vtk", a->vtk,
      "also write each run's final shape as DIR/vtk/<index>-<case>-<solver>-N<n>-tol<t>.vtp "
      "(VTK XML PolyData, bench/harness/vtk_output.h)");
  cmd->callback([a, cmd] {
    if (cmd->count("--resume") > 0) a->resume = true;
    CommandStatus() = RunRun(*a);
  });

  auto summary_dir = std::make_shared<std::string>();
  CLI::App* sum = app.add_subcommand(
      "summary",
      "DIR/summary.txt and DIR/summary.json (observed orders, cheapest method per "
      "accuracy level; bench/harness/summary.h) from DIR/runs.csv");
  sum->add_option("dir", *summary_dir, "results folder (runs.csv)")->required();
  sum->callback(
      [summary_dir] { CommandStatus() = RunSummary(*summary_dir, std::cout, std::cerr); });

  auto dir = std::make_shared<std::string>();
  auto reference = std::make_shared<std::string>();
  CLI::App* fig = app.add_subcommand("figures", "DIR/figures/*.pdf|png and DIR/tables/*.tex");
  fig->add_option("dir", *dir, "results folder (runs.csv and summary.json)")->required();
  fig->add_option("--reference", *reference,
                  "another code's work-precision points (JSON, as data/reference/beamdyn.json) "
                  "drawn beside the race")
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
  fig->callback([dir, reference] {
    // paper/figures.py with JB_PYTHON or Debian's python3 (bench/harness/python_process.h).
    // JB_BINARY: this binary, which figures.py runs for the shapes, paths and histories.
    std::error_code ec;
    const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    std::vector<std::string> args = {*dir};
    if (!reference->empty()) args.insert(args.end(), {"--reference", *reference});
    std::vector<std::pair<std::string, std::string>> env;
    if (!self.empty()) env.emplace_back("JB_BINARY", self);
    const int rc = RunPython(DataFile("paper/figures.py"), args, env);
    CommandStatus() = rc == 0 ? 0 : 2;
  });

  CLI::App* cases = app.add_subcommand("cases", "list the analytic cases");
  cases->callback([] {
    for (const auto& c : AllCases())
      std::cout << c->Name() << "\n    " << c->Description() << "\n    error: " << c->ErrorMeasure()
                << ", expected order "
                << (c->ExpectedOrder() == 0 ? std::string("exact")
                                            : std::to_string(c->ExpectedOrder()))
                << "\n";
    CommandStatus() = 0;
  });
}

}  // namespace jb
