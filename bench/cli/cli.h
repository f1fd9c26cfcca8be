// SPDX-License-Identifier: MIT
// The `jointbench` command line: its subcommands (docs/cli.md).
// Exit status: 0 converged, 1 not converged (the JSON still says why), 2 bad input.
#pragma once

namespace jb {
int RunCli(int argc, char** argv);
}
