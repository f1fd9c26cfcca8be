// SPDX-License-Identifier: MIT
// The `jointbench` command line (DESIGN.md §5): solve, solvers, and (later) critical, path, run.
// Exit status: 0 converged, 1 not converged (the JSON still says why), 2 bad input.
#pragma once

namespace jb {
int RunCli(int argc, char** argv);
}
