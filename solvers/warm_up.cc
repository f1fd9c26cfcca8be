// SPDX-License-Identifier: MIT
#include "solvers/warm_up.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "solvers/solver.h"

namespace jb {

double WarmUpOnce(const Solver& solver, const Problem& like, const SolverOptions& options) {
  static std::mutex mutex;
  static std::set<std::string>* done = new std::set<std::string>;  // never destroyed
  const Kinematics kinematics = like.scene().kinematics;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!done->insert(solver.Name() + (kinematics == Kinematics::kHelicoidal ? "/h" : "/m")).second)
      return 0;
  }
  // A fresh instance from the registry: the caller's may carry an observer or settings that
  // must not see another problem.
  const std::unique_ptr<Solver> fresh = MakeSolver(solver.Name());
  if (!fresh) return 0;
  const auto t0 = std::chrono::steady_clock::now();
  Scene s;
  s.name = "warm-up";
  s.kinematics = kinematics;
  BeamSpec b;
  b.id = "b1";
  b.length = 1;
  b.elements = 1;
  b.section.EA = b.section.GA1 = b.section.GA2 = 1e4;
  b.section.EI1 = b.section.EI2 = b.section.GJ = 1;
  s.beams = {b};
  LoadSpec m;
  m.type = LoadType::kTipMoment;
  m.value_W = Vec3(0, 0.5 * M_PI, 0);
  s.loads = {m};
  const Problem p(s);
  SolverOptions quiet = options;
  quiet.verbose = false;
  quiet.record_trajectory = false;
  quiet.max_seconds = quiet.max_seconds > 0 ? std::min(quiet.max_seconds, 0.05) : 0.05;
  VecX x = p.x_ref();
  try {
    fresh->Solve(p, quiet, &x);  // its own warm-up is done: no recursion
  } catch (...) {
    // A solver that cannot take this scene (a plug-in that needs joints, say): the warm-up is
    // only for timing, and the user's solve must not fail for a problem it never saw.
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace jb
