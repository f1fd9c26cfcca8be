// SPDX-License-Identifier: MIT
// DIR/run.json: what a results folder needs to be reproduced and compared. Written by the
// runner (runner.h: this record, then start and end times, command line, jobs, shard, the
// resumed flag, run counts and the resolved suite) and by `jointbench merge` (merge.h:
// format_version, merged_from and the shards' records).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace jb {

// run.json's `format_version`; raised when a reader would misread the file.
inline constexpr int kRunRecordFormatVersion = 1;

// The start of run.json: format_version (kRunRecordFormatVersion), machine (CPU model, cores,
// OS), compiler and flags, library versions (Ceres, Eigen, GSL, yaml-cpp), git revision with a
// dirty flag.
nlohmann::json BuildEnvironmentRecord();
// UTC time in ISO 8601.
std::string NowIso8601();

}  // namespace jb
