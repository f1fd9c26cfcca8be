// SPDX-License-Identifier: MIT
// The scene: the immutable description of an open chain of beams, as the user declared it in a
// YAML file (docs/design.md). Nothing here is assembled or solved; see models/problem.h.
//
// Units: any consistent set (lengths L, forces F): stiffnesses EA, GA in F, EI, GJ in F L^2,
// pivot springs in F L / rad, prismatic springs in F / L, distributed loads in F / L.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "models/joints/joint_spec.h"
#include "models/types.h"
#include "solvers/solver_options.h"

namespace jb {

// Diagonal section stiffness of energy (5), generalised: material shear/axial stiffness
// C = diag(GA1, GA2, EA) acting on (v_1, v_2, v_3 - 1) and bending/torsion stiffness
// D = diag(EI1, EI2, GJ) acting on (u_1, u_2, u_3) - curvature0. The report's isotropic section
// is GA1 = GA2 = G S, EA = E S, EI1 = EI2 = E I, GJ = 2 G I (its torsion term is G I u_3^2).
struct Section {
  double EA = 0, GA1 = 0, GA2 = 0;
  double EI1 = 0, EI2 = 0, GJ = 0;
  Vec3 curvature0 = Vec3::Zero();  // u^0, material components, 1/L
  Vec3 C() const { return {GA1, GA2, EA}; }
  Vec3 D() const { return {EI1, EI2, GJ}; }
};

struct BeamSpec {
  std::string id;
  double length = 0;  // l_i, L
  int elements = 0;   // N
  Section section;
  // First beam: R_WB of its reference frame at s = 0 (columns d_1, d_2, d_3; from `direction`
  // and `normal`). Later beams: the relative rotation R_PC with R_ref(child, 0) =
  // R_ref(parent, l) * R_PC. The `rotation` key holds the matrix R_1 of (1), whose row i are the
  // components of e^2_i in the basis e^1, so R_PC = R_1^T.
  Mat3 rotation = Mat3::Identity();
  int line = 0;  // line of the beam's entry in the scene file, for messages
};

// kJoint: a joint to the ground, `joint` of any registered type except pivot (the pivot
// support (9) keeps its own keys): its parent frame is the first beam's reference frame at the
// origin, fixed, and R_PC = I, so node 0 of the first beam is the joint's child frame.
enum class SupportType { kClamp, kPivot, kJoint };

struct SupportSpec {
  SupportType type = SupportType::kClamp;
  Vec3 axis_W = Vec3::UnitZ();  // u_0 of (9), unit; only for kPivot
  JointSpec joint;              // only for kJoint
  int line = 0;
};

// Tip loads act at the beam's last node; distributed ones along the beam, lumped to its nodes
// (models/load_lumping.h). Forces are dead. Moments are conservative about their fixed axis:
// potential -M . Theta with Theta the accumulated rotation up to the point of application
// (docs/design.md: a dead moment has no potential in 3D; in a plane both coincide).
enum class LoadType { kTipForce, kDistributedForce, kTipMoment, kDistributedMoment };

struct LoadSpec {
  LoadType type = LoadType::kTipForce;
  int beam = 0;                 // index into Scene::beams
  Vec3 value_W = Vec3::Zero();  // F (force), F / L (distributed), F L (moment), world frame
  // A distributed load's density as a polynomial in s / l (s from the beam's start, l its
  // length): sum_k polynomial_W[k] (s / l)^k, world components; empty: the constant value_W.
  std::vector<Vec3> polynomial_W;
  int line = 0;
  bool Distributed() const {
    return type == LoadType::kDistributedForce || type == LoadType::kDistributedMoment;
  }
};

enum class Kinematics { kMidpoint, kHelicoidal };

// The optional `solver:` block of a scene; the command line overrides any of it.
struct SolverSpec {
  std::string name;  // empty: the command line's default (bench/cli/commands.h kDefaultSolver)
  // The options given, by name: the common options of a scene's scope (tolerance,
  // max_iterations, max_seconds) and those of the registered solvers (solvers/solver_options.h),
  // each checked against its spec. Whether the solver finally chosen declares them is checked
  // when it is chosen (bench/cli/commands.h ChooseSolver).
  OptionValues options;
  std::map<std::string, int> option_lines;  // the line of each option's key
  int line = 0;
};

struct Scene {
  std::string name;
  std::string file;  // path the scene was read from ("" when built in code)
  // `plugins:`, resolved (relative to the file's folder), loaded when the scene was read.
  std::vector<std::string> plugins;
  std::vector<BeamSpec> beams;
  SupportSpec support;
  std::vector<JointSpec> joints;  // joints.size() == beams.size() - 1; joint k: beams k, k+1
  std::vector<LoadSpec> loads;
  std::optional<SolverSpec> solver;
  Kinematics kinematics = Kinematics::kMidpoint;

  int BeamIndex(const std::string& id) const {
    for (size_t i = 0; i < beams.size(); ++i)
      if (beams[i].id == id) return static_cast<int>(i);
    return -1;
  }
  double TotalLength() const {
    double l = 0;
    for (const auto& b : beams) l += b.length;
    return l;
  }
};

// Deterministic unit vector orthogonal to `d3` (the default `normal`): the projection of the
// world z axis, or of the x axis when |d3_z| >= 0.9.
Vec3 DefaultNormal(const Vec3& d3);

// Reference frame R_WB = [d1 d2 d3] from a direction d3 and a normal d1 (both unit, orthogonal).
Mat3 FrameFromDirectionNormal(const Vec3& d3, const Vec3& d1);

}  // namespace jb
