// SPDX-License-Identifier: MIT
// Deformed shapes as VTK XML PolyData (.vtp, ASCII, VTK file format 1.0) and load paths as a
// ParaView collection (.pvd): `solve --vtk OUT.vtp`, `path --vtk DIR`, `run --vtk`.
// Written to a temporary file and renamed (nothing half-written).
//
// A .vtp of a state x holds, for an open chain of B beams with N_b elements and J joints:
//   Points  the nodes of every beam (beam 0 nodes 0..N_0, then beam 1, ...), then one point
//           per joint at the child beam's first node (where the pivot is; a prismatic joint's
//           child starts `slide` along its axis from the parent's end);
//   Verts   one vertex cell per joint (cells 0..J-1);
//   Lines   one two-point line cell per element (cells J...), together the centreline of each
//           beam as a polyline;
//   PointData  d1, d2, d3 (the directors, spatial), beam, node, s (arc length in the
//           reference, L);
//   CellData   kind (0 element, 1 joint), beam (the element's, or the joint's child),
//           strain_shear_axial (v - e3, material components: (4) of the report), curvature
//           (kappa - u0, material, 1/L: (3)), force (the internal force, spatial, F: the
//           conjugate of the chord, n = R_e C (v - e3) for the midpoint rule, R_e = R_n exp(h
//           kappa / 2), and n = R_n T(h kappa)^-T C (v - e3) for the helicoidal kinematics),
//           moment (m = R_e D (kappa - u0), spatial, F L), joint_angle (rad), joint_slide (L),
//           joint_rotation (the turn of the child's start frame relative to the parent's end
//           frame against the reference, a world rotation vector, rad: any joint type),
//           joint_at_bound (1 on the stop);
//           fields that do not apply to a cell are 0.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "models/problem.h"

namespace jb {

// The .vtp text of state x.
std::string ShapeVtp(const Problem& problem, const VecX& x);
// Writes it to `path` atomically; throws std::runtime_error naming the path on failure.
void WriteShapeVtp(const std::string& path, const Problem& problem, const VecX& x);
// A .pvd collection of (file relative to the .pvd, time) pairs, e.g. the load factor.
void WritePvd(const std::string& path, const std::vector<std::pair<std::string, double>>& steps);

}  // namespace jb
