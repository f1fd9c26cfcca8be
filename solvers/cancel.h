// SPDX-License-Identifier: MIT
// A process-wide request to stop the solves in progress: a Ctrl-C in the Python module
// (bench/python/module.cc) sets it from its signal handler. Every solver loop checks it with its
// caps (Budget::Check, solvers/budget.h; Ceres' iteration callback) and stops; Solver::Solve
// then reports status `interrupted`. The flag is
// a lock-free atomic, safe to set from a signal handler; whoever sets it clears it.
#pragma once

namespace jb {

void RequestCancel();
void ClearCancel();
bool CancelRequested();

}  // namespace jb
