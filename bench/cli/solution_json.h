// SPDX-License-Identifier: MIT
// The JSON of a solved scene (DESIGN.md §5, `jointbench solve --json`).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "models/problem.h"
#include "solvers/extrapolation.h"
#include "solvers/solver.h"

namespace jb {

nlohmann::json SolutionToJson(const Problem& problem, const VecX& x, const Report& report);

// DESIGN.md §3: "extrapolated": {"beams": [{"id", "tip": {"position", "directors"}}],
// "joints": [{"angle", "slide"}], "error_estimate": e}.
nlohmann::json ExtrapolationToJson(const ExtrapolationResult& r);

// Writes `j` to `path` atomically (a temporary file renamed into place). Throws on failure.
void WriteJsonFile(const std::string& path, const nlohmann::json& j);

}  // namespace jb
