// SPDX-License-Identifier: MIT
#include "bench/cli/cli.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/harness/build_info.h"
#include "bench/harness/data_files.h"
#include "models/plugin.h"

namespace jb {
namespace {

// The values of every `--plugin PATH` and `--plugin=PATH` before a `--`, in order.
std::vector<std::string> PluginArguments(int argc, char** argv) {
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a == "--plugin" && i + 1 < argc)
      paths.push_back(argv[++i]);
    else if (a.rfind("--plugin=", 0) == 0)
      paths.push_back(a.substr(9));
  }
  return paths;
}

}  // namespace

int RunCli(int argc, char** argv) {
  // Plug-ins first, before the commands are made: their solvers' options become flags
  // (SolverFlags), and their joint types must be known when a scene is read.
  for (const std::string& path : PluginArguments(argc, argv)) {
    try {
      LoadPlugin(path);
    } catch (const PluginError& e) {
      std::cerr << "jointbench: " << e.what() << "\n";
      return 2;
    }
  }
  CLI::App app{"jointbench: joint models in chains of geometrically exact beams"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionLine() + "\ndata: " + DataDir(),
                       "print the version, the git revision and build of this binary, and exit");
  RegisterSolveCommand(app);
  RegisterSolversCommand(app);
  RegisterJointsCommand(app);
  RegisterAnalysisCommands(app);
  RegisterVerifyCommand(app);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  RegisterRunCommand(app, command_line);
  RegisterHarnessCommands(app);
  RegisterRaceCommand(app, command_line);
  RegisterHistoryCommand(app);
  // Every command, and any added later, takes --plugin (loaded above; here for parsing and help)
  // and states the exit codes in its --help (docs/cli.md#exit-status).
  const std::string exit_codes =
      "Exit status: 0 success; 1 no convergence (solve, critical, path: the output still "
      "says why), a regression (compare, history report --fail-on-regression) or an order off by "
      "more than 10 % (verify); 2 bad "
      "input (scene, suite, flag, plug-in), a scene verify cannot manufacture, or an output "
      "that cannot be written; 130 interrupted (run, race: resume with --resume).";
  app.footer(exit_codes);
  std::vector<std::string> plugins;
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    command
        ->add_option("--plugin", plugins,
                     "load the plug-in PATH.so first (repeatable; docs/plugins.md)")
        ->type_name("PATH.so");
    command->footer(exit_codes);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return CommandStatus();
}

}  // namespace jb
