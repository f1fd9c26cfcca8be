// SPDX-License-Identifier: MIT
// Breaks of the model made on purpose, for the tests that check that `verify`
// (bench/verify/manufactured.h) reports each one with a wrong order, or says why it cannot
// (tests/bench/verify/model_breaks_test.cc). All are off; nothing but those tests turns one on.
// Each costs one predictable branch where it is read.
#pragma once

namespace jb {

struct ModelBreaks {
  // The pivot spring's torque Q'(phi) with the wrong sign in the joint's analytic gradient
  // (PivotPart::SpringDerivative, models/joints/joint_parts.h), its energy Q unchanged: what the
  // gradient-based solvers (newton-rtr, the flows, ceres-equilibrium) solve is then wrong.
  bool pivot_torque_sign = false;
  // A constant added to that torque (0: none): on a stiff pivot the joint's error is then a
  // constant below the solves' floor, which verify must not take for the solves' rounding.
  double pivot_torque_bias = 0;
  // The rigid-turn curvature term of the chord retraction's Hessian (ChordRetraction::
  // AddCurvature, models/chord_retraction.h) left out: it changes the solvers' steps, not the
  // discrete equations, so the solution (and what verify measures) stays the same.
  bool retraction_curvature = false;
  // The shear terms (GA1, GA2) left out of every element's energy (Problem's element data,
  // models/problem.cc): the chain keeps no transverse stiffness between its nodes.
  bool shear_energy = false;
};

// The one instance, in the library (so that the test binary and the library read the same).
extern ModelBreaks g_model_breaks;

}  // namespace jb
