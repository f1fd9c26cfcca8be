// SPDX-License-Identifier: MIT
// Property test on random jointed chains with stops (tests/support/random_chain.h): the default
// solver (newton-rtr, default options) ends converged at a stable equilibrium (no negative
// eigenvalue of the reduced tangent), and its energy is not above the stable energy that another
// solver reaches from the same start (the default must not stop at a higher local minimum than
// a plain descent finds). Seeded: 200 chains against gradient-flow-h1 and ceres-equilibrium here;
// the `long` label runs 2000 against every solver. A failure prints the chain as a scene file.
// A chain can have several stable states, and another solver may descend into a lower one from
// the same start: measured, 2 of the 2000 long chains (seed 100154 with gradient-flow-h1, and one
// more), both states converged and stable. The long test allows 1 in 500 such
// chains and lists them; newton-rtr ending unconverged or unstable is never allowed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "models/problem.h"
#include "models/scene/scene_reader.h"
#include "solvers/solver.h"
#include "tests/support/random_chain.h"

namespace jb {
namespace {

using namespace jb::testing;

struct Counts {
  int chains = 0, converged_stable = 0, compared = 0, others_failed = 0;
};

// Checks one chain; false (with the reason in *why) when the property does not hold.
// *lower_minimum: another solver's stable state is lower (a distinct local minimum).
bool DefaultSolverIsBest(unsigned seed, const std::vector<std::string>& others, Counts* c,
                         std::string* why, bool* lower_minimum) {
  *lower_minimum = false;
  const std::string yaml = RandomChainYaml(seed);
  const Problem p(ReadSceneString(yaml, "random-chain-" + std::to_string(seed) + ".yaml"));
  ++c->chains;
  VecX x = p.x_ref();
  const Report r = MakeSolver("newton-rtr")->Solve(p, SolverOptions{}, &x);
  if (!r.converged() || r.negative_eigenvalues != 0 || !std::isfinite(r.energy)) {
    *why = "newton-rtr: " + r.FullReport() + "\n" + yaml;
    return false;
  }
  ++c->converged_stable;
  for (const std::string& name : others) {
    VecX y = p.x_ref();
    const Report o = MakeSolver(name)->Solve(p, SolverOptions{}, &y);
    if (!o.converged() || o.negative_eigenvalues != 0) {
      ++c->others_failed;
      continue;
    }
    ++c->compared;
    const double slack = 1e-9 * std::max(1.0, std::abs(o.energy));
    if (r.energy > o.energy + slack) {
      char line[200];
      std::snprintf(line, sizeof line, "newton-rtr's energy %.12g is above %s's %.12g\n", r.energy,
                    name.c_str(), o.energy);
      *why = line + yaml;
      *lower_minimum = true;
      return false;
    }
  }
  return true;
}

void RunProperty(unsigned first_seed, int chains, const std::vector<std::string>& others,
                 int allowed_lower_minima) {
  Counts c;
  std::vector<std::string> failures, lower;
  for (int i = 0; i < chains; ++i) {
    std::string why;
    bool lower_minimum = false;
    if (!DefaultSolverIsBest(first_seed + i, others, &c, &why, &lower_minimum))
      (lower_minimum ? lower : failures).push_back(why);
  }
  std::printf("random chains: %zu with a lower stable state found by another solver\n",
              lower.size());
  for (const std::string& l : lower) std::printf("%s\n", l.c_str());
  EXPECT_LE(static_cast<int>(lower.size()), allowed_lower_minima);
  std::printf(
      "random chains: %d, newton-rtr converged and stable on %d; %d comparisons with other "
      "solvers' stable states (%d runs of theirs not converged or unstable)\n",
      c.chains, c.converged_stable, c.compared, c.others_failed);
  EXPECT_TRUE(failures.empty()) << failures.size() << " chains fail; the first:\n"
                                << failures.front();
}

TEST(RandomChains, DefaultSolverEndsAtTheLowestStableState) {
  RunProperty(1, 200, {"gradient-flow-h1", "ceres-equilibrium"}, 0);
}

TEST(RandomChains, LongDefaultSolverEndsAtTheLowestStableStateAgainstEverySolver) {
  std::vector<std::string> others;
  for (const std::string& s : SolverNames())
    if (s != "newton-rtr") others.push_back(s);
  RunProperty(100001, 2000, others, 2000 / 500);
}

}  // namespace
}  // namespace jb
