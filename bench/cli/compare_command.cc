// SPDX-License-Identifier: MIT
// `jointbench compare BASE NEW [--error-threshold R] [--time-noise T] [--brief]` and
// `jointbench merge OUT SHARD_DIR... [--force]` (the logic is in bench/harness/compare.h and
// merge.h).
// compare exits 0 with no accuracy or status regression, 1 with one (or a row missing in NEW),
// 2 on bad input; times never fail. merge exits 0, or 2 on bad input (nothing written).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/harness/compare.h"
#include "bench/harness/merge.h"

namespace jb {
namespace {

struct CompareArgs {
  std::string base, now;
  CompareOptions options;
};

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
  MergeOptions options;
};

void RegisterCompare(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "accuracy/status regressions and time ratios of NEW results against BASE");
  cmd->add_option("BASE", a->base, "baseline results folder (with runs.csv) or runs.csv")
      ->required();
  cmd->add_option("NEW", a->now, "new results folder (with runs.csv) or runs.csv")->required();
  cmd->add_option("--error-threshold", a->options.error_threshold,
                  "relative error growth that fails (default 0.1: error_new > 1.1 max(error_base, "
                  "F), F = max(10 tolerance, 1e-14): errors below the floor F are equal)");
  cmd->add_option("--time-noise", a->options.time_noise,
                  "time ratios within [1/(1+T), 1+T] are noise (default 0.25); times never fail");
  cmd->add_flag("--brief", a->options.brief, "no per-row table: regressions and summary only");
  cmd->callback(
      [a] { CommandStatus() = RunCompare(a->base, a->now, a->options, std::cout, std::cerr); });
}

void RegisterMerge(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "join shard results folders into OUT/runs.csv (sorted by index) and OUT/run.json");
  cmd->add_option("OUT", a->out, "merged results folder (created; must be empty)")->required();
  cmd->add_option("SHARD_DIR", a->shards, "shard results folders (runs.csv and run.json)")
      ->required();
  cmd->add_flag("--force", a->options.force, "write into a non-empty OUT");
  cmd->callback(
      [a] { CommandStatus() = RunMerge(a->out, a->shards, a->options, std::cout, std::cerr); });
}

}  // namespace

void RegisterHarnessCommands(CLI::App& app) {
  RegisterCompare(app);
  RegisterMerge(app);
}

}  // namespace jb
