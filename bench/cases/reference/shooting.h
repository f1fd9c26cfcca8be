// SPDX-License-Identifier: MIT
// An independent reference solver: shooting on the continuum equations (6)-(7) of the seed
// report, beam by beam from s = 0, with the joints (12)-(15), (30)-(37) in reduced coordinates.
// It shares no code with the discretised problem (models/problem.h): it integrates the ODE
//   r' = R v,  R' = R hat(u),  n' = -f,  m' = -r' x n,
//   v = e3 + C^-1 R^T n,  u = u0 + D^-1 R^T m          (constitutive law (6) inverted)
// with an adaptive Runge-Kutta-Prince-Dormand 8(9) method (gsl_odeiv2 rk8pd) and solves the
// boundary and joint conditions for the unknown internal force n(0), moment m(0) and joint
// coordinates with Powell's hybrid method (gsl_multiroot hybrids, finite-difference Jacobian).
// Joints of every registered type are crossed through their JointModel alone (models/joints/
// joint_model.h: ChildFrame, PullBack, PotentialGradient, the blocks' kinds and bounds), with no
// code per type: the child's start frame is ChildFrame, the transmitted force and moment follow
// from PullBack (the transpose of the joint's tangent map), and the joint's equilibrium is
// J^T [n; m] = grad Q on its tangent coordinates (shooting.cc derives the signs).
// Its accuracy is that of the ODE tolerance (about 1e-11 relative), far below any mesh error,
// so the harness uses it as the "exact" solution of cases that have no closed form.
//
// Loads are dead: tip forces, distributed forces (per unit length, constant or polynomial in s/l)
// and tip moments (a dead moment here; the harness uses tip moments only in planar cases, where the
// scene's conservative moment about a fixed axis and a dead moment coincide).
//
// Units: those of the scene (forces F, lengths L); angles in radians.
#pragma once

#include <string>
#include <vector>

#include "models/joints/joint_model.h"
#include "models/scene/scene.h"
#include "models/types.h"

namespace jb {

struct ShootingOptions {
  double ode_tolerance = 1e-12;   // relative and absolute (scaled, see shooting.cc) ODE tolerance
  double root_tolerance = 1e-12;  // on the max norm of the dimensionless equations
  int max_iterations = 200;       // root-finder iterations per solve (per load step, per set)
  double load_factor = 1.0;       // lambda: the loads applied are lambda * scene.loads
  int continuation_steps = 1;     // K: solve at lambda k/K, k = 1..K, each warm-started

  // True when every option is in range; otherwise false with a message in *error.
  bool IsValid(std::string* error) const;
};

// The pose of one beam at both of its ends, in the world frame.
struct ShootingBeamResult {
  Vec3 tip_position_W = Vec3::Zero();    // r(l)
  Mat3 tip_R_W = Mat3::Identity();       // [d1 d2 d3] at s = l
  Vec3 start_position_W = Vec3::Zero();  // r(0)
  Mat3 start_R_W = Mat3::Identity();     // [d1 d2 d3] at s = 0
};

struct ShootingResult {
  bool converged = false;
  int iterations = 0;   // root-finder iterations, summed over load steps and active sets
  double residual = 0;  // max norm of the dimensionless equations at the returned state
  std::vector<ShootingBeamResult> beams;
  // One entry per joint (scene.joints order): the state values named "angle" and "slide" of
  // joint_states[k], 0 for a joint without one (a universal joint's are angle1, angle2):
  // joint_angles[k] = phi of R_C = R_P Rot(e_a, phi) R_PC (about the shared director d_a);
  // joint_slides[k] = delta of r_C = r_P + delta c (c the slide axis, unit).
  std::vector<double> joint_angles, joint_slides;
  // Per joint: its state as named values (JointModel::State of the solved coordinates: a
  // universal joint's angle1, angle2; a spherical joint's rotation_1..3, theta in the parent's
  // end frame), and its ambient coordinates (the model's blocks one after the other, rotations
  // as unit quaternions (w, x, y, z)).
  std::vector<std::vector<NamedValue>> joint_states;
  std::vector<std::vector<double>> joint_coordinates;
  // Pivot support only: phi0 of R(0) = R_ref Rot(e_j0, phi0), positive about the reference
  // director d_j0 (which is +axis_W or -axis_W).
  double support_angle = 0;
  // Joint support only (support: {type: spherical, ...}): its ambient coordinates and named
  // state, crossed at s = 0 like a joint whose parent frame is the first beam's reference frame.
  std::vector<double> support_coordinates;
  std::vector<NamedValue> support_state;
  // n(0) and m(0) of beam 0 (about r(0) = 0): minus the support's reaction force and moment.
  Vec3 base_force_W = Vec3::Zero();
  Vec3 base_moment_W = Vec3::Zero();
  std::string message;  // why it failed, or "converged"

  std::string BriefReport() const;
};

// Equilibrium of the scene's chain under dead loads (load_factor * loads), by shooting from
// s = 0. `initial_guess` (its base moment, joint coordinates and support angle; the base force is
// always the total applied force) may be null: the guess is then the statically determinate
// internal force and moment of the undeformed chain, with joint coordinates 0 (rotations the
// identity). A guess's joint coordinates are its joint_coordinates when they fit the joints'
// models, else its joint_angles and joint_slides for the blocks named "angle" and "slide"; a
// guess that gives neither is ignored.
// Scene::kinematics and the beams' element counts are ignored (there is no mesh).
ShootingResult SolveByShooting(const Scene& scene, const ShootingOptions& options,
                               const ShootingResult* initial_guess = nullptr);

}  // namespace jb
