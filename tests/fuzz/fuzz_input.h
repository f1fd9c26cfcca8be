// SPDX-License-Identifier: MIT
// What the fuzzer (tests/fuzz/scene_fuzzer.cc) does with one input, shared with the replay of
// the inputs it found (tests/fuzz/fuzz_regression_test.cc): the text is read as a scene and as
// a suite; a scene that reads is assembled (models/problem.h) and its energy and gradient are
// evaluated at the reference state. Bad input must end in InputError (the FILE:LINE: key 'x'
// message of the command line); anything else escaping, a crash, a sanitizer report or a
// non-finite energy of an accepted scene is a bug.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "bench/harness/suite.h"
#include "models/energy_model.h"
#include "models/problem.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"

namespace jb::fuzz {

// Returns normally for accepted and for rejected input; throws std::logic_error for a bug that
// is not a crash (a non-finite energy of an accepted scene).
inline void FuzzOneInput(const std::string& text) {
  try {
    const Scene scene = ReadSceneString(text, "<fuzz>");
    // Keep a fuzzed mesh small: the point is the reader and the builder, not a big solve.
    int elements = 0;
    for (const BeamSpec& b : scene.beams) elements += b.elements;
    if (elements <= 4096) {
      const Problem problem(scene);
      const EnergyModel energy(problem);
      VecX g;
      const double e = energy.Gradient(problem.x_ref(), &g);
      if (!std::isfinite(e) || !g.allFinite())
        throw std::logic_error("an accepted scene has a non-finite energy at its reference state");
    }
  } catch (const InputError&) {
  }
  try {
    (void)ReadSuiteString(text, "<fuzz>");
  } catch (const InputError&) {
  }
}

}  // namespace jb::fuzz
