// SPDX-License-Identifier: MIT
// Random jointed chains as a new user writes them (the property test of
// tests/solvers/random_chains_test.cc): 2 to 5 beams of length 0.3 to 1 and 16 elements, the
// first along x with normal y; sections with EA from 2e2 to 3e6 (log-uniform), GA = 0.4 to 1 EA,
// EI from 0.3 to 10, GJ = 0.5 to 1.5 EI, and a reference curvature about d2 on half of them;
// joints drawn from pivot (axis 1 or 2, linear or cosine law, kappa 0.1 to 1), prismatic (slide
// axis x, kappa 1 to 20, bound 0.01 to 0.2, fixed or convected), cylindrical (axis 3, slide
// axis x, kappa 0.1 to 6, kappa_slide 1 to 60, bound 0.1, linear) and rigid; a tip force with
// components in [-1, 1] on the last beam and, on one chain in three, a distributed force along
// -z of up to 1.5 on a random beam. The scene is YAML text, so that a failure prints a file that
// reproduces it with `jointbench solve`. Deterministic for a seed.
#pragma once

#include <cmath>
#include <random>
#include <sstream>
#include <string>

namespace jb::testing {

inline std::string RandomChainYaml(unsigned seed) {
  std::mt19937 gen(seed);
  auto uniform = [&gen](double a, double b) { return std::uniform_real_distribution<>(a, b)(gen); };
  auto pick = [&gen](int n) { return std::uniform_int_distribution<>(0, n - 1)(gen); };
  const int beams = 2 + pick(4);
  std::ostringstream y;
  y.precision(17);
  y << "name: random-chain-" << seed << "\nbeams:\n";
  for (int b = 0; b < beams; ++b) {
    const double EA = std::pow(10.0, uniform(2.3, 6.5)), EI = uniform(0.3, 10);
    y << "  - {id: b" << b << ", length: " << uniform(0.3, 1.0)
      << ", elements: 16, section: {EA: " << EA << ", GA: " << EA * uniform(0.4, 1.0)
      << ", EI: " << EI << ", GJ: " << EI * uniform(0.5, 1.5);
    if (pick(2)) y << ", curvature0: [0, " << uniform(-1, 1) << ", 0]";
    y << "}";
    if (b == 0) y << ", direction: [1, 0, 0], normal: [0, 1, 0]";
    y << "}\n";
  }
  y << "support: {type: clamp}\njoints:\n";
  for (int j = 0; j + 1 < beams; ++j) {
    switch (pick(4)) {
      case 0:
        y << "  - {type: pivot, axis: " << 1 + pick(2) << ", kappa: " << uniform(0.1, 1)
          << ", law: " << (pick(2) ? "linear" : "cosine") << "}\n";
        break;
      case 1:
        y << "  - {type: prismatic, axis: [1, 0, 0], kappa: " << uniform(1, 20)
          << ", bound: " << uniform(0.01, 0.2) << ", convected: " << (pick(2) ? "true" : "false")
          << "}\n";
        break;
      case 2:
        y << "  - {type: cylindrical, axis: 3, slide_axis: [1, 0, 0], kappa: " << uniform(0.1, 6)
          << ", kappa_slide: " << uniform(1, 60) << ", bound: 0.1, law: linear}\n";
        break;
      default:
        y << "  - {type: rigid}\n";
    }
  }
  y << "loads:\n  - {type: tip_force, beam: b" << beams - 1 << ", value: [" << uniform(-1, 1)
    << ", " << uniform(-1, 1) << ", " << uniform(-1, 1) << "]}\n";
  if (pick(3) == 0)
    y << "  - {type: distributed_force, beam: b" << pick(beams) << ", value: [0, 0, "
      << -uniform(0, 1.5) << "]}\n";
  return y.str();
}

}  // namespace jb::testing
