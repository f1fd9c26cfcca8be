// SPDX-License-Identifier: MIT
// The work-precision race: which method reaches each accuracy level first, on four cases,
// against the points of a reference code (BeamDyn's, data/reference/beamdyn.json).
//
//   RaceSuite(quick): the cases curved-cantilever-45-600-ks (the exact 45-degree arc with
//   BeamDyn's section), pure-bending-72 (a 72-degree roll-up), elastica-60 and two-link-pivot
//   (data/scenes/two_link_pivot.yaml); every solver x kinematics (midpoint, helicoidal) x
//   Richardson extrapolation (no, two levels, three levels); meshes 1 ... 256 (per solver capped
//   where its time would only add to the slow end; three levels at half the cap, the same finest
//   mesh); tolerances 1e-6, 1e-9, 1e-12; the median of 11 timed
//   repetitions after a warm-up, as the reference's timings. quick: newton-rtr and ceres-energy,
//   meshes 1 ... 16, 3 repetitions (the CI and the tests).
//   RaceTable: for each case and accuracy level of the summary (kAccuracyLevels, summary.h:
//   1e-4 ... 1e-10, none at the rounding floor), its cheapest run, the converged run of least
//   wall time whose error is at most the level (method, N, tolerance, time), and the
//   reference's least time at that level with the ratio reference / jointbench (Markdown).
//   ReadReferencePoints: {"name": ..., "source": ..., "cases": {CASE: [{"error": e,
//   "seconds": t}, ...]}} (data/reference/beamdyn.json), errors in the case's own measure.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "bench/harness/run_row.h"
#include "bench/harness/suite.h"

namespace jb {

Suite RaceSuite(bool quick);

struct ReferencePoint {
  double error = 0, seconds = 0;
};
struct ReferencePoints {
  std::string name;  // e.g. "BeamDyn"
  std::map<std::string, std::vector<ReferencePoint>> cases;
};
ReferencePoints ReadReferencePoints(const std::string& path);  // throws InputError

std::string RaceTable(const std::vector<RunRow>& rows, const ReferencePoints& reference);

}  // namespace jb
