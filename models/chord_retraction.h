// SPDX-License-Identifier: MIT
// The chord-rotating retraction of the product manifold, for the solvers' steps, and the
// second-order term it adds to the pull-back of J_0.
//
// Why. The retraction of models/problem.h adds position increments: a step that turns a chain
// by omega moves its nodes along tangents, r + omega x r, and stretches every chord by
// |c|(sqrt(1 + |omega|^2) - 1) ~ |omega|^2 |c| / 2. The strain energy of that stretch is
// EA |omega|^4 |c| / 8 per element, absent from the quadratic model: with EA L^2 / EI large
// a trust region only takes rotations up to ~ sqrt(8 EI / (EA h^2)), where that stretch
// matches the bending terms EI omega^2 / h of the model (the step counts
// before and after: docs/performance.md, "Slenderness").
//
// What. Each chord c_k = r_k - r_{k-1} of a beam (element k, k = 1..N) is rebuilt from its
// axial-shear strain at the new rotations: with P(q_{k-1}, q_k) the map from the strain v to
// the chord of models/element.h ((4): midpoint c = h R_e v; helicoidal c = h R_{k-1} T(phi) v),
// v_k = P^-1 c_k at x, and dc_k the first-order change of P(q_{k-1}(t), q_k(t)) v_k along the
// step (one forward-mode direction),
//   r'_k = r_k + dr_k + s_0 + sum_{j<=k} [ P(q'_{j-1}, q'_j) v_j - c_j - dc_j ],
// where node 0 is the beam's start frame (the support's, or the joint's child frame at the
// retracted parent end and coordinates) and s_0 the second-order part of its motion
// (r'_0 - r_0 - dr_0, dr_0 the tangent map of ChildFrame). So
//   * R(x, 0) = x and dR/dxi(0) = identity: a retraction, and Newton converges quadratically;
//   * a step that only turns the frames (dr_k - dr_{k-1} = dc_k) leaves every element's v
//     exactly as it was: no stretch, no shear; in particular a rigid turn is exact;
// and the sum is formed as r_k + dr_k + (small second-order terms), so that no rounding builds
// up along long chains. Rotations, angles and slides retract as in models/problem.h.
//
// The pull-back F(xi) = J_0(R(x, xi)) has the Hessian of the additive retraction
// (models/tangent_model.h) plus the second derivative of the positions weighted by their
// gradient g_r. AddCurvature adds its rigid-turn part: sum_k w_k^T M_k w_k,
// M_k = sym(G_k c_k^T) - (G_k . c_k) I, with w_k the element's mean rotation increment
// (w_1 = omega_1, w_k = (omega_{k-1} + omega_k) / 2) and G_k the sum of g_r over the nodes
// that chord k carries (nodes k..N of its beam and every later beam). It is exact along rigid
// turns (then P(q') v = exp(w) c) and differs from the exact term by O(|g| |omega_k -
// omega_{k-1}|) otherwise, which the trust region's ratio test absorbs and which vanishes at a
// solution (Newton stays quadratic). For a dead tip load P it is the load stiffness of finite
// rotations, -P . (w x (w x c)). Not included: the second-order terms of the joints' own
// kinematics (a convected slide's offset delta c turned by the parent); they vanish with the
// slide.
#pragma once

#include <vector>

#include "models/problem.h"
#include "models/tangent_model.h"

namespace jb {

// One per solve: Retract and AddCurvature reuse internal buffers (no allocation per call), so
// an object is not to be shared between threads.
class ChordRetraction {
 public:
  // `pattern`: the lower-triangular pattern of TangentModel::pattern().
  ChordRetraction(const Problem& problem, PatternView pattern);

  // x_out = R(x, xi). x_out must not alias x.
  void Retract(const VecX& x, const VecX& xi, VecX* x_out) const;
  // H (lower triangle, on the constructor's pattern: the slots it adds to are found there) +=
  // factor times the curvature term above at x, for the tangent gradient g (factor -1 takes it out
  // again, to within rounding).
  void AddCurvature(const VecX& x, const VecX& g, SparseMatrix* H, double factor = 1.0) const;

 private:
  struct Chord {
    int beam = 0, node = 0;  // chord from node - 1 to node
    int omega_prev = -1;     // tangent offset of omega_{node-1} (-1: node 0, not an unknown)
    int omega = 0;           // tangent offset of omega_node
    int position = 0;        // tangent offset of r_node
    // Where AddCurvature adds: for node block i (ChordBlocks) and its column c, the slot of
    // the block's first row in that column (the diagonal for a diagonal block), when the
    // column's rows are one run of the pattern (runs true); else found per entry.
    int run[3][3] = {};
    bool runs = false;
  };
  const Problem& problem_;
  // The constructor's pattern, whose pairs it validated: AddCurvature's H must have its size.
  int pattern_rows_ = 0, pattern_nonzeros_ = 0;
  std::vector<Chord> chords_;
  mutable std::vector<std::vector<NodeFrame>> frames_;
};

}  // namespace jb
