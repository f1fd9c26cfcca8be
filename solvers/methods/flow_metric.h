// SPDX-License-Identifier: MIT
// The metrics G of the gradient flows x' = -grad_G J_0(x), dimensionless (positions measured in
// L = Problem::length_scale(), arc length in L):
//   l2: lumped L^2 mass per node. A node of mass m (h inside a beam, h/2 at the free end,
//       h_parent/2 + h_child/2 at the last node of a beam followed by a joint, node 0 of
//       beam 0 a Dirichlet node) weighs m / L^3 on dr and 2 m / L on omega, the 2 from the
//       directors, sum_j |omega x d_j|^2 = 2 |omega|^2.
//   h1: the Sobolev metric of the report's norm (24), per Cartesian component of dr and of
//       omega, A = M / L + L K (lumped mass, the 1D stiffness matrix with 1/h entries), weighted
//       1 / L^2 on dr and 2 on omega. Node 0 of beam 0 is a Dirichlet node (the row is removed;
//       its element still stiffens node 1). The norm (24) adds lengths to pure numbers; the
//       scaling by L makes it dimensionless.
//   stiffness: the fixed SPD stiffness of the scene (ReferenceStiffness,
//       solvers/measure/convergence.h).
//   Joint coordinates (pivot-support angle, joint angles, slides) carry a diagonal weight, the
//   mass of the rigid motion they impose on the part of the chain downstream of them:
//   2 l_down / L for an angle, l_down / L^3 for a slide.
//
// Joints in the h1 metric. Node 0 of a later beam is not an unknown: it is the joint's child
// frame. The metric couples each beam's node 1 to the parent's node N as if the joint were
// rigid (so every component is ONE tridiagonal system along the whole chain), but in the
// coordinates relative to the joints:
//   psi_n = xi_n - sum over the support angle and the joints upstream of node n of T_c dc,
// T_c = (dr, domega) of the child's start frame per unit of joint coordinate c at x (the
// joint's axis; forward-mode differentiation of JointModel::ChildFrame), and
//   G = J^T (A (+) W) J,   J: (xi, dc) -> (psi, dc),   G^{-1} = J^{-1} (A (+) W)^{-1} J^{-T}.
// A rigid motion of the downstream chain about a joint then costs only its diagonal weight, so
// the h1 iteration count does not grow with N (docs/performance.md has the comparison with a
// rigid joint and with decoupled beams, whose counts grow with N). The pivot support uses the
// same device (T = (0, u_0)). The l2 metric has J = I.
// G^{-1} is applied by the Thomas algorithm on the tridiagonal A, factored once per problem in
// a preallocated workspace; an application allocates nothing.
#pragma once

#include <memory>
#include <vector>

#include "solvers/linalg/stiffness_factor.h"

namespace jb {

// kStiffness: the stiffness-weighted Sobolev metric of gradient-flow-h1 (`metric: stiffness`),
// G = the fixed SPD stiffness of the scene (solvers/measure/convergence.h, ReferenceStiffness):
// every component of (24) weighted by its section stiffness (GA, EA on r', EI, GJ on the rotation
// gradient) and the springs on the joint coordinates, made positive definite along mechanisms.
enum class FlowMetric { kL2, kH1, kStiffness };

// The metric G at a point of K, over the tangent coordinates of models/problem.h. Built once
// per problem (factorisation of A included); SetPoint updates the joint axes T_c and the set
// of held slides. Contract: Apply and ApplyInverse are inverse to each other, G is symmetric
// positive definite on the free tangent space (held slides excluded: their components of the
// results are zero).
class FlowMetricWorkspace {
 public:
  FlowMetricWorkspace(const Problem& problem, FlowMetric metric);

  // Joint axes at x; `held[i]` for coordinate i (in the order of coordinate_blocks()) holds it.
  void SetPoint(const VecX& x, const std::vector<bool>& held);
  void SetPoint(const VecX& x) { SetPoint(x, std::vector<bool>(coordinates_.size(), false)); }

  // v = G^{-1} w (w a covector, e.g. dJ_0), and w = G v.
  void ApplyInverse(const VecX& w, VecX* v);
  void Apply(const VecX& v, VecX* w);

  // The two halves of ApplyInverse, for steps built in the relative coordinates:
  // z = (A (+) W)^{-1} J^{-T} w, and xi = J^{-1} z_rel where the coordinate entries of z_rel
  // are the actual coordinate increments.
  void RelativeInverse(const VecX& w, VecX* z);
  void FromRelative(const VecX& z_rel, VecX* xi) const;

  // Blocks of the scalar coordinates (support angle, joint coordinates), in chain order.
  std::vector<int> coordinate_blocks() const;

  // G as a sparse matrix in tangent coordinates, lower triangle on `pattern` (the TangentModel
  // pattern), for the implicit integrator (solvers/methods/implicit_flow.h). l2: the diagonal
  // above. h1: A (+) W with the joints rigid in the metric (a joint's coordinates carry their
  // diagonal weight, and node 1 of a child beam is coupled to the parent's last node), the sparse
  // form; the relative coordinates of the explicit steps make G dense in the joint columns.
  // kStiffness: the reference stiffness.
  SparseMatrix Matrix(PatternView pattern) const;

 private:
  struct Node {            // one unknown node of the chain, in chain order
    int pos = 0, rot = 0;  // tangent offsets of dr and omega
  };
  static constexpr int kSupportJoint = -2;
  struct Coordinate {
    int block = 0, tangent = 0;
    int first_node = 0;  // chain index of the first node downstream of it
    int joint = -1;      // -1: the pivot support; kSupportJoint: a joint support
    int index = 0;       // tangent coordinate index within the joint
    double weight = 1;
    Eigen::Matrix<double, 6, 1> T = Eigen::Matrix<double, 6, 1>::Zero();
    bool held = false;
  };
  void BuildChain();
  void Factor();
  void SolveA(double* y, int stride) const;  // A^{-1} in place on y[k * stride], k over nodes
  void ChildFrameTangent(const VecX& x, Coordinate* c) const;
  void FactorStiffness(const std::vector<int>& held);

  const Problem& problem_;
  FlowMetric metric_;
  std::vector<Node> nodes_;
  std::vector<Coordinate> coordinates_;
  // A = M / L + L K (h1) or M / L (l2): diagonal, sub-diagonal, and its LDL^T factors.
  VecX diag_, off_, l_, inv_d_;
  double w_pos_ = 1, w_rot_ = 2;
  // Scratch, sized once.
  Eigen::Matrix<double, 6, Eigen::Dynamic> buf_;
  VecX rel_;
  // kStiffness: G and its factorisation (refactored when the held slides change).
  SparseMatrix stiffness_;
  std::unique_ptr<StiffnessFactor> stiffness_factor_;
  std::vector<int> stiffness_held_;
};

}  // namespace jb
