// SPDX-License-Identifier: MIT
// DIR/run.json: what a results folder needs to be reproduced and compared (DESIGN.md §6).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace jb {

// Machine (CPU model, cores, OS), compiler and flags, library versions (Ceres, Eigen, GSL,
// yaml-cpp), git revision with a dirty flag.
nlohmann::json BuildEnvironmentRecord();
// UTC time in ISO 8601.
std::string NowIso8601();

}  // namespace jb
