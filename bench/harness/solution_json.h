// SPDX-License-Identifier: MIT
// The JSON of a solved scene (`jointbench solve --json`; schema in docs/design.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "models/problem.h"
#include "solvers/analyses/extrapolation.h"
#include "solvers/solver.h"

namespace jb {

nlohmann::json SolutionToJson(const Problem& problem, const VecX& x, const Report& report);

// The "extrapolated" block:: {"beams": [{"id", "tip": {"position", "directors"}}],
// "joints": [{"angle", "slide"}], "error_estimate": e, "levels": 2 | 3}.
nlohmann::json ExtrapolationToJson(const ExtrapolationResult& r);

// Writes `j` to `path` atomically (a temporary file renamed into place). Throws on failure.
void WriteJsonFile(const std::string& path, const nlohmann::json& j);

}  // namespace jb
