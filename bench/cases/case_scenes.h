// SPDX-License-Identifier: MIT
// Builders shared by the case files: sections, beams and loads of scenes built in code (the
// fields of docs/design.md; joints: JointSpec::Pivot, ::Prismatic, ... of
// models/joints/joint_spec.h), and the shooting reference (bench/cases/reference/shooting.h)
// as the exact solution of a case without a closed form.
//
// Units: those of the scene (forces F, lengths L).
#pragma once

#include <cstdio>
#include <limits>
#include <string>

#include "bench/cases/analytic_case.h"
#include "bench/cases/reference/shooting.h"

namespace jb::cases {

// Diagonal section (GA, GA, EA, EI, EI, GJ) of (5), generalised as in models/scene/scene.h.
inline Section IsoSection(double EA, double GA, double EI, double GJ) {
  Section s;
  s.EA = EA;
  s.GA1 = s.GA2 = GA;
  s.EI1 = s.EI2 = EI;
  s.GJ = GJ;
  return s;
}

// A beam of `length` (L) with `elements` elements; `rotation` is the first beam's R_WB or a later
// beam's R_PC (identity: it continues its parent straight).
inline BeamSpec Beam(const std::string& id, double length, int elements, const Section& section,
                     const Mat3& rotation = Mat3::Identity()) {
  BeamSpec b;
  b.id = id;
  b.length = length;
  b.elements = elements;
  b.section = section;
  b.rotation = rotation;
  return b;
}

inline LoadSpec Load(LoadType type, int beam, const Vec3& value_W) {
  LoadSpec l;
  l.type = type;
  l.beam = beam;
  l.value_W = value_W;
  return l;
}

// The exact solution of a case without a closed form: the shooting reference of the same scene
// (its mesh is ignored), to ode and root tolerances of 1e-12. Prints why when it fails.
inline ShootingResult ShootingExact(const Scene& scene, int continuation_steps = 1) {
  ShootingOptions o;
  o.continuation_steps = continuation_steps;
  ShootingResult res = SolveByShooting(scene, o);
  if (!res.converged)
    std::fprintf(stderr, "%s: shooting reference failed: %s\n", scene.name.c_str(),
                 res.BriefReport().c_str());
  return res;
}

// |r_tip - r_exact| / L for the tip of beam b; infinite when the shooting failed.
inline double RelativeTipError(const Problem& problem, const VecX& x, int beam,
                               const ShootingResult& exact) {
  if (!exact.converged) return std::numeric_limits<double>::infinity();
  return (TipPosition(problem, x, beam) - exact.beams[beam].tip_position_W).norm() /
         problem.scene().TotalLength();
}

}  // namespace jb::cases
