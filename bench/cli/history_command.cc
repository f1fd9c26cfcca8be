// SPDX-License-Identifier: MIT
// `jointbench history add RESULTS_DIR... [--db FILE]` stores results folders in the history
// database (bench/history/history_db.h); `jointbench history report OUT.html [--db FILE]
// [--fail-on-regression]` writes its static page (history_report.h), reading the database only.
// Both exit 0, or 2 on bad input (a folder without runs.csv or run.json, a malformed row, a
// folder already stored, a file that is not a history, an output that cannot be written):
// `add` stores all of its folders or none. report exits 1 with
// --fail-on-regression when a regression is flagged.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bench/cli/commands.h"
#include "bench/harness/merge.h"
#include "bench/history/history_db.h"
#include "bench/history/history_report.h"

namespace jb {
namespace {

struct HistoryArgs {
  std::string db = kDefaultHistoryDb;
  std::vector<std::string> dirs;
  std::string out;
  bool fail_on_regression = false;
};

int RunAdd(const HistoryArgs& a) {
  try {
    HistoryDb db(a.db);
    const std::vector<long> ids = db.AddResults(a.dirs);  // all or nothing
    for (size_t i = 0; i < ids.size(); ++i)
      std::cout << "history: " << a.dirs[i] << " stored as run " << ids[i] << " in " << a.db
                << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "jointbench history add: " << e.what() << "\n";
    return 2;
  }
}

int RunReport(const HistoryArgs& a) {
  try {
    const History h = BuildHistory(HistoryDb(a.db, HistoryDb::Mode::kReadOnly).Runs());
    const std::filesystem::path parent = std::filesystem::path(a.out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    WriteFileAtomically(a.out, HistoryHtml(h, a.db));
    std::cout << "history: " << a.out << ": " << h.runs.size() << " run(s), " << h.cases.size()
              << " case(s), " << h.Regressions() << " regression(s)\n";
    return a.fail_on_regression && h.Regressions() > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "jointbench history report: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void RegisterHistoryCommand(CLI::App& app) {
  auto a = std::make_shared<HistoryArgs>();
  CLI::App* history = app.add_subcommand(
      "history", "store results folders in a history database and write its HTML report");
  history->require_subcommand(1);
  CLI::App* add = history->add_subcommand(
      "add", "store results folders (runs.csv and run.json) as runs of the history");
  add->add_option("RESULTS_DIR", a->dirs, "results folders of run, race or merge")
      ->required()
      ->check(CLI::ExistingDirectory);
  add->add_option("--db", a->db, "history database (SQLite; created when absent)")
      ->capture_default_str();
  add->callback([a] { CommandStatus() = RunAdd(*a); });
  CLI::App* report = history->add_subcommand(
      "report",
      "write the history as one static HTML page: cheapest time to each accuracy "
      "level across the stored runs, regressions flagged");
  report->add_option("OUT.html", a->out, "the page to write")->required();
  report->add_option("--db", a->db, "history database")->capture_default_str();
  report->add_flag("--fail-on-regression", a->fail_on_regression,
                   "exit 1 when a regression is flagged (time beyond the noise band, a level "
                   "lost, an error grown)");
  report->callback([a] { CommandStatus() = RunReport(*a); });
}

}  // namespace jb
