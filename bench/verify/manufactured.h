// SPDX-License-Identifier: MIT
// Verification of a scene by a manufactured solution (`jointbench verify`, docs/cli.md#verify): the
// scene's beams, sections, joints and support are kept, its loads replaced by those that make a
// chosen smooth state exact, and the discrete problem is solved on a sequence of meshes; the
// errors against the manufactured state must fall at the discretisation's order (2).
//
// The manufactured state (material-frame statics of each beam, K the curvature, N and M the
// internal force and moment in the beam's directors, C = (GA1, GA2, EA), D = (EI1, EI2, GJ), u0
// the reference curvature; Gamma = C^-1 N, M = D (K - u0) as the element's energy):
//   M' + K x M + (e3 + Gamma) x N = 0,   N' + K x N + f = 0   (f the distributed force density
//   in the directors; no distributed moment, so that every solver's potential holds it).
// K1, K2 and the axial force N3 are chosen polynomials in s; the moment balance's first two
// components give the shear forces, N2 = b1 / (N3 a - 1), N1 = b2 / (1 - N3 a) with
// b = -(M' + K x M) and a = 1/GA - 1/EA, and its third gives the torsion, GJ K3' = -(K x M)_3,
// a polynomial when GA1 = GA2 (a section with GA1 != GA2 is refused). So the state has bending in
// both directions, torsion (varying where EI1 != EI2), stretch and shear, all varying along s,
// and its only loads are the dead density f(s) = -R (N' + K x N) and a tip force. The chain is
// built from its free tip backwards: the tip has m = 0 (K = u0) and the chosen force; at each
// joint the coordinates are solved from the child's start force and moment through the joint's
// own law, J^T [n; m] = grad Q (PullBack and PotentialGradient of its JointModel: no code per
// joint type, plug-ins included), which then give the parent's end force and moment, and so
// the parent's end curvature and its slope. A soft joint would move far under the child's
// start wrench: that wrench (force and bending moment; the torsion is the chain's) is scaled
// down through the child's shape terms until the joint's coordinates are moderate
// (VerifyResult::joint_wrench_scales). A joint support is solved as a
// joint whose parent is the fixed frame at the origin; a pivot support (about a bending director)
// turns by the amplitude, the first beam's start moment about its axis zero. The kinematics r' = R
// (e3 + Gamma), R' = R K^ are integrated forwards from the support (GSL rk8pd, 1e-13); joints whose
// axes are fixed in space make the statics depend on the frames, so statics and kinematics are
// iterated to a fixed point. Loads on a mesh: the consistent nodal forces int f phi_n ds (4-point
// Gauss per element) and the tip force at the last node.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/problem.h"
#include "models/scene/scene.h"
#include "solvers/solver.h"

namespace jb {

// The default meshes for `levels` Richardson levels: 8, 16, 32, 64; with three levels 2, 4, 8,
// 16 (their finest solves, 8 ... 64, are already at the solves' floor of about 1e-10 from
// N = 8 on: order 6 is seen on the coarse meshes only).
std::vector<int> DefaultVerifyMeshes(int levels);

struct VerifyOptions {
  std::vector<int> elements = DefaultVerifyMeshes(0);  // per beam, increasing
  // Rotations of the manufactured bending, rad (strains scale with it); 0: from the scene's own
  // loads (SceneAmplitude). Reduced where a joint's coordinates cannot otherwise be moderate.
  double amplitude = 0;
  // Richardson levels (0: none): each mesh N solves N and 2N (2), or N, 2N and 4N (3), and
  // compares the extrapolation of the nodal values at the N + 1 common nodes, x_2N + (x_2N -
  // x_N) / 3 for two (RichardsonWeights; rotations and rotation blocks through rotation vectors
  // about the finest): expected order 4, or 6.
  int extrapolate_levels = 0;
  // Tests only: put each element's load on its first node (a first-order lumping), which
  // verify must report as a wrong order.
  bool wrong_lumping = false;
};

struct VerifyLevel {
  int elements = 0;
  Report report;
  double position_error = 0;  // max |r_n - r(s_n)| / L
  double rotation_error = 0;  // max angle(R_n R(s_n)^T), rad
  double joint_error = 0;     // max over coordinates (angles rad, slides / L, rotations rad)
};

struct VerifyResult {
  std::vector<VerifyLevel> levels;
  double order_position = 0, order_rotation = 0, order_joints = 0;
  double expected_order = 2;
  // How many of the finest meshes an order left out because their error was at the floor
  // 10 * tolerance (the orders are then from the last two meshes above it).
  int order_meshes = 0;
  double amplitude = 0;  // the one used (reduced from the option's until the joints are moderate)
  // Where it came from: "option", "scene" (the scene's own load-induced bending), or
  // "default (...)" with the reason the scene's could not be used.
  std::string amplitude_source;
  bool has_joints = false;
  // The joint coordinates are exact at the rounding floor on the last two meshes (a slide is
  // set by the transmitted force alone, which the discrete chain carries exactly), or their
  // errors never rose above the floor 10 * tolerance, showed no order, and fell 10 times when
  // the finest mesh was solved 100 times tighter (joints_resolved_tighter): no order.
  bool joints_exact = false;
  bool joints_resolved_tighter = false;
  bool passed = false;
  // Per joint, the scale of the wrench (force and bending moment) its child's start transmits:
  // 1, or less for a soft joint (DesignBeam in manufactured.cc), for reports.
  std::vector<double> joint_wrench_scales;
  // A joint support's manufactured coordinates (ambient; empty for a clamp) and the scale of
  // the wrench beam 0 transmits to it.
  std::vector<double> support_coordinates;
  double support_wrench_scale = 1;
  // The manufactured joint coordinates (ambient, per joint), for reports.
  std::vector<std::vector<double>> joint_coordinates;
  std::string message;  // what went wrong in the solves ("a solve did not converge"), or empty
  // The manufactured frames at the nodes of the finest mesh (per beam, nodes 0..N).
  std::vector<std::vector<NodeFrame>> exact_nodes;
  // The manufactured loads as scene loads (what `--write-scene` writes, manufactured_scene.h):
  // per beam the world-frame density f_W(s) = R(s) f(s) fitted by a polynomial in s / l
  // (coefficients of (s/l)^0, (s/l)^1, ...; least squares at Chebyshev points, the degree from
  // 6 to 14 whose largest residual is least), that residual relative to max |f_W| over the
  // chain, and the tip force on the last beam.
  std::vector<std::vector<Vec3>> density_polynomials;
  double density_fit_error = 0;
  Vec3 tip_force_W = Vec3::Zero();
};

// The bending the scene's own loads induce, as verify's amplitude: the scene solved with its
// loads from the reference state on kSceneAmplitudeElements elements per beam by the default
// solver (newton-rtr, default options, at most kSceneAmplitudeSeconds), so that the amplitude
// depends on the scene alone; then the largest over its elements of l |log(R_n^T R_n+1) / h -
// u0| (l the beam's length: the rotation that curvature turns over the beam), clamped to
// [0.15, 0.3] rad. 0.3 when the scene has no loads or that solve does not converge; *source
// says which ("scene" or "default (why)").
inline constexpr int kSceneAmplitudeElements = 16;
inline constexpr double kSceneAmplitudeSeconds = 10;
double SceneAmplitude(const Scene& scene, std::string* source);

// Throws InputError (naming the scene file) for what verify cannot manufacture: a torsion
// pivot support, a section with GA1 != GA2, a joint whose law has no solution with moderate turns
// for the manufactured stress (a soft joint's transmitted moment is scaled down first, then the
// amplitude), a slide beyond its stop.
VerifyResult Verify(const Scene& scene, const Solver& solver, const SolverOptions& solver_options,
                    const VerifyOptions& options);

nlohmann::json VerifyToJson(const Scene& scene, const std::string& solver,
                            const VerifyResult& result);

}  // namespace jb
