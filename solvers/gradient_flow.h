// SPDX-License-Identifier: MIT
// gradient-flow-l2 and gradient-flow-h1 (DESIGN.md §3.3): the gradient flow
//   x' = -grad_G J_0(x)
// on the configuration manifold K. The default integrator is linearly implicit
// (solvers/implicit_flow.h, `integrator: implicit`); this file holds the metrics and the explicit
// integrator (`integrator: explicit`), steps with a retraction,
//   x_{k+1} = P( Retract(x_k, -tau_k G^{-1} dJ_0(x_k)) ),
// P the projection of the slides onto their stops [-B, B] (33), and adaptive step control that
// accepts a step only if it decreases the energy, so that J_0 never increases over the
// accepted iterates:
//   projected Armijo (Bertsekas): J_0(x_new) - J_0(x) <= c1 <dJ_0, xi>, c1 = 1e-4, xi the
//     tangent step actually taken (= -tau G^{-1} dJ_0 when no slide reaches its stop);
//   below rounding (|<dJ_0, xi>| < 1024 eps max(|J_0|, F_s L)) two evaluations of J_0 differ
//     by noise (3e-16 rms at |J_0| ~ 1, measured), and testing them for a strict decrease stalls
//     the flow at residuals ~1e-6 (measured on the two-link chain: the stiff axial modes carry
//     energies far below the rounding of J_0). There the difference is the trapezoidal rule
//     1/2 <dJ_0(x) + dJ_0(x_new), xi> along the retraction (Hager and Zhang's approximate
//     Armijo condition), which must be negative and satisfy the same Armijo inequality; the
//     energy of the new iterate is continued as J_0(x) plus that difference (this is the value
//     that Report::energy_trajectory records; it agrees with a direct evaluation of J_0 to its
//     rounding). The flow then reaches residuals ~1e-12 before no step decreases the energy.
// After an accepted step the next trial tau doubles (or is the Barzilai-Borwein step below),
// capped so that a step is at most one unit long in the metric, tau <= 1 / |dJ_0|_{G^{-1}}; a
// rejected step is retried with tau / 4. The first trial step is 0.1 long in the metric (the
// metric scale: 0.1 rad of mean rotation, or 0.1 L of mean displacement).
//
// Barzilai-Borwein trial steps (GradientFlowSettings::barzilai_borwein, default on): after each
// accepted step s with gradient change y, the next trial tau alternates between
// BB1 = <s, G s> / <s, y> and BB2 = <s, y> / <y, G^{-1} y> (Dai-Fletcher alternation; the
// doubled tau when <s, y> <= 0), clipped to the cap, then the same backtracking, so every
// accepted step still decreases the energy. Measured on the two-link pivot chain of the tests
// (EA = GA = 1e3, EI = GJ = 1, kappa = 2, 4 + 4 elements, residual 1e-8), iterations:
//                    no BB                  BB1      BB2      alternating (kept)
//   l2               > 200000 (res 0.12)    58387    74843    22720
//   h1               79833                  2369     1343     700
// and with 8 + 8 elements l2 85542 (alternating) against > 200000 without BB, h1 1055 / 76637.
// Metrics G (dimensionless: positions measured in L = Problem::length_scale(), arc length in L):
//   l2: lumped L^2 mass per node. A node of mass m (h inside a beam, h/2 at the free end,
//       h_parent/2 + h_child/2 at the last node of a beam followed by a joint, node 0 of
//       beam 0 a Dirichlet node) weighs m / L^3 on dr and 2 m / L on omega, the 2 from the
//       directors, sum_j |omega x d_j|^2 = 2 |omega|^2.
//   h1: the Sobolev metric of the report's norm (24), per Cartesian component of dr and of
//       omega, A = M / L + L K (lumped mass, the 1D stiffness matrix with 1/h entries), again
//       weighted 1 / L^2 on dr and 2 on omega. Node 0 of beam 0 is a Dirichlet node (the row
//       is removed; its element still stiffens node 1).
//   Joint coordinates (pivot-support angle, joint angles, slides) carry a diagonal weight, the
//   mass of the rigid motion they impose on the part of the chain downstream of them:
//   2 l_down / L for an angle, l_down / L^3 for a slide.
//
// Joints in the h1 metric. Node 0 of a later beam is not an unknown: it is the joint's child
// frame. The metric couples each beam's node 1 to the parent's node N as if the joint were
// rigid (the child's element 0 contributes L / h to the chain, so every component is ONE
// tridiagonal system along the whole chain), but in the coordinates relative to the joints:
//   psi_n = xi_n - sum over the support angle and the joints upstream of node n of T_c dc,
// T_c = (dr, domega) of the child's start frame per unit of joint coordinate c at x (the
// joint's axis; by forward-mode differentiation of JointModel::ChildFrame), and
//   G = J^T (A (+) W) J,   J: (xi, dc) -> (psi, dc),   G^{-1} = J^{-1} (A (+) W)^{-1} J^{-T}.
// A rigid motion of the downstream chain about a joint then costs only its diagonal weight.
// The pivot support uses the same device (T = (0, u_0)), so that node 0 of beam 0 is a
// Dirichlet node for every component. The l2 metric has J = I.
// The two simpler choices were measured and rejected (h1 iterations to residual 1e-8 on two
// links of N elements each, EA = GA = 1e3, EI = GJ = 1, at N = 8 / 16 / 32 / 64):
//   cosine pivot, kappa = 2:   relative 1055/1214/902/939,  rigid 2386/4154/5011/7346,
//                              Neumann 2087/3145/4261/4512;
//   the same on a pivot support: relative 1263/1045/1009/1002, rigid 4121/7461/16516/26776,
//                              Neumann 9699/23605/35461/>113000;
//   prismatic (fixed axis):    relative 717/722/578/496, rigid 711/568/554/671,
//                              Neumann 1726/1921/3145/3515;
//   cylindrical:               relative 1012/1017/778/1024, rigid 1467/1305/1629/6819,
//                              Neumann 14876/23012/25635/29981.
// With the joint simply rigid in the metric, turning the downstream chain about a pivot pays
// the stiffness L / h across the joint; with a Neumann end at each node 1 (beams decoupled in
// the metric) moving the child relative to its parent is cheap in the metric but costs EA / h
// or EI / h in energy: both grow with N.
// G^{-1} is applied by the Thomas algorithm on the tridiagonal A, factored ONCE per problem in
// a preallocated workspace; an iteration allocates nothing beyond the energy evaluator's own.
//
// Slides at a stop whose gradient pushes outward are held (their component of dJ_0 is dropped
// and they leave the change of coordinates), the same rule as the shared KKT residual. A slide
// that reaches its stop within a step is clamped, the downstream chain following it (the step
// is built in the relative coordinates psi).
//
// Stopping: EquilibriumResidual <= tolerance (kConverged); options.max_iterations accepted
// steps (kMaxIterations); options.max_seconds (kMaxTime); a step that can no longer change x
// at double precision without increasing the energy (kFailed, "the energy cannot be decreased
// further at double precision", with the residual reached).
//
// Iterations: a gradient flow takes hundreds (h1) to tens of thousands (l2) of steps where the
// Newton-like solvers take tens. The h1 count does not grow with N (cantilever, tip force,
// residual 1e-8: 282, 454, 522, 413, 347, 289 steps at N = 8 ... 256), but it grows with the
// slenderness EA L^2 / EI (an isotropic metric does not see the near-inextensibility); the l2
// count grows like N^2 (12346, 51711, 239089 at N = 8, 16, 32). Its caps (CapsFor) are
// 200000 steps or 120 s for h1, 2000000 steps or 8 s for l2.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "solvers/solver.h"
#include "solvers/stiffness_factor.h"

namespace jb {

// kStiffness: the stiffness-weighted Sobolev metric of gradient-flow-h1 (`metric: stiffness`),
// G = the fixed SPD stiffness of the scene (solvers/convergence.h, ReferenceStiffness): every
// component of (24) weighted by its section stiffness (GA, EA on r', EI, GJ on the rotation
// gradient) and the springs on the joint coordinates, made positive definite along mechanisms.
enum class FlowMetric { kL2, kH1, kStiffness };

// Settings of one solver instance (not of a solve): what is specific to the gradient flows and
// not part of the shared SolverOptions.
struct GradientFlowSettings {
  bool barzilai_borwein = true;  // alternating BB1/BB2 trial steps (see the header comment)
  // Test hook: called with the initial point (iteration 0) and every accepted iterate.
  std::function<void(int iteration, const VecX& x)> observer;
};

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
  // pattern), for the implicit integrator (solvers/implicit_flow.h). l2: the diagonal above.
  // h1: A (+) W with the joints rigid in the metric (a joint's coordinates carry their diagonal
  // weight, and node 1 of a child beam is coupled to the parent's last node), the sparse form;
  // the relative coordinates of the explicit steps make G dense in the joint columns.
  // kStiffness: the reference stiffness.
  SparseMatrix Matrix(const SparseMatrix& pattern) const;

 private:
  struct Node {            // one unknown node of the chain, in chain order
    int pos = 0, rot = 0;  // tangent offsets of dr and omega
  };
  struct Coordinate {
    int block = 0, tangent = 0;
    int first_node = 0;  // chain index of the first node downstream of it
    int joint = -1;      // -1: the pivot support
    int index = 0;       // coordinate index within the joint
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

class GradientFlowSolver : public Solver {
 public:
  explicit GradientFlowSolver(FlowMetric metric, GradientFlowSettings settings = {})
      : metric_(metric), settings_(std::move(settings)) {}
  std::string Name() const override {
    return metric_ == FlowMetric::kL2 ? "gradient-flow-l2" : "gradient-flow-h1";
  }
  std::string Description() const override {
    return metric_ == FlowMetric::kL2
               ? "gradient flow on the manifold, lumped L2 metric; linearly implicit steps "
                 "(--integrator explicit: BB/Armijo steps, which grow like N^2)"
               : "gradient flow on the manifold, H1 (Sobolev) metric (24) or --metric stiffness; "
                 "linearly implicit steps (--integrator explicit: BB/Armijo steps)";
  }
  // The defaults are the implicit integrator's; the explicit one takes 1e3..1e6 steps of a few
  // microseconds per element (l2 stops at 8 s: its steps grow like N^2).
  SolverCaps Caps() const override { return {5000, 600}; }
  SolverCaps CapsFor(const SolverOptions& options) const override {
    if (options.integrator != "explicit") return Caps();
    return metric_ == FlowMetric::kL2 ? SolverCaps{2000000, 8} : SolverCaps{200000, 120};
  }

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override;

  FlowMetric metric_;
  GradientFlowSettings settings_;
};

}  // namespace jb
