// SPDX-License-Identifier: MIT
#include "bench/cli/cli.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "bench/cli/commands.h"

namespace jb {

int RunCli(int argc, char** argv) {
  CLI::App app{"jointbench: joint models in chains of geometrically exact beams"};
  app.require_subcommand(1);
  RegisterSolveCommand(app);
  RegisterSolversCommand(app);
  RegisterJointsCommand(app);
  RegisterAnalysisCommands(app);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  RegisterRunCommand(app, command_line);
  RegisterHarnessCommands(app);
  RegisterRaceCommand(app, command_line);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return CommandStatus();
}

}  // namespace jb
