// SPDX-License-Identifier: MIT
// `jointbench race [--out DIR] [--quick] [--reference FILE] [--jobs K] [--resume [DIR]]
// [--no-figures]`: the work-precision race of bench/harness/race.h. Runs RaceSuite into
// DIR/runs.csv (the harness of `run`: progress, resume, run.json, summary.txt and summary.json),
// writes DIR/race.md (the table "case x accuracy level -> cheapest method and its time" of the
// summary, against the reference points), copies the reference
// file to DIR/reference.json and draws DIR/figures/race.pdf|png (paper/figures.py --reference).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "bench/cli/commands.h"
#include "bench/harness/data_files.h"
#include "bench/harness/merge.h"
#include "bench/harness/python_process.h"
#include "bench/harness/race.h"
#include "bench/harness/runner.h"
#include "models/scene/scene_error.h"

namespace jb {
namespace {

struct RaceArgs {
  std::string out_dir = "results/race", reference, resume_dir;
  bool quick = false, resume = false, no_figures = false;
  int jobs = 1;
  std::string command_line;
};

int RunRace(const RaceArgs& a) {
  try {
    const std::string reference_path =
        a.reference.empty() ? DataFile("data/reference/beamdyn.json") : a.reference;
    const ReferencePoints reference = ReadReferencePoints(reference_path);
    if (a.jobs < 1) throw InputError("<command line>", 0, "--jobs", "expected K >= 1");
    const Suite suite = RaceSuite(a.quick);
    RunnerOptions o;
    o.out_dir = a.resume && !a.resume_dir.empty() ? a.resume_dir : a.out_dir;  // as `run`
    o.resume = a.resume;
    o.jobs = a.jobs;
    o.command_line = a.command_line;
    std::cerr << "suite '" << suite.name << "': " << ExpandSuite(suite).size() << " runs -> "
              << o.out_dir << "/runs.csv\n";
    const RunnerResult r = RunSuite(suite, o);
    if (r.interrupted) {
      std::cerr << "interrupted: resume with jointbench race --resume " << o.out_dir << "\n";
      return 130;
    }
    const std::string table = RaceTable(r.rows, reference);
    std::cout << table;
    WriteFileAtomically(o.out_dir + "/race.md", table);
    std::filesystem::copy_file(reference_path, o.out_dir + "/reference.json",
                               std::filesystem::copy_options::overwrite_existing);
    if (a.no_figures) return 0;
    return RunPython(DataFile("paper/figures.py"),
                     {o.out_dir, "--reference", o.out_dir + "/reference.json"}) == 0
               ? 0
               : 2;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jointbench race: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void RegisterRaceCommand(CLI::App& app, const std::string& command_line) {
  auto a = std::make_shared<RaceArgs>();
  a->command_line = command_line;
  CLI::App* cmd = app.add_subcommand(
      "race",
      "the work-precision race: cheapest method per case and accuracy level, against a "
      "reference code's points");
  cmd->add_option("--out", a->out_dir,
                  "results folder (runs.csv, summary.json, race.md, figures/)");
  cmd->add_flag("--quick", a->quick, "newton-rtr and ceres-energy, N <= 16, 3 repetitions");
  cmd->add_option("--reference", a->reference,
                  "reference points (JSON; default data/reference/beamdyn.json)");
  cmd->add_option("--jobs", a->jobs, "runs at a time (timings then compete for cores)");
  cmd->add_option("--resume", a->resume_dir,
                  "skip the runs already in DIR/runs.csv (DIR: the value, else --out), as `run`")
      ->expected(0, 1)
      ->each([a](const std::string&) { a->resume = true; });
  cmd->add_flag("--no-figures", a->no_figures, "the table only");
  cmd->callback([a, cmd] {
    if (cmd->count("--resume") > 0) a->resume = true;
    CommandStatus() = RunRace(*a);
  });
}

}  // namespace jb
