// SPDX-License-Identifier: MIT
// The rows of the discrete weak form [P] (Theoreme 4.1) of ceres-equilibrium, assembled once per
// evaluation point: per unknown block b its row R_b = grad_b J_0 / s_b (J_0 of (29), tangent
// coordinates of models/energy_model.h) and the Jacobian blocks dR_b/dx_c for the blocks c it
// shares a term with:
//   position r_n:    d J_0 / d r        (force imbalance, F)     s_b = F_s
//   quaternion q_n:  d J_0 / d omega    (moment imbalance, F L)  s_b = F_s L,  q <- exp(omega) q
//   angle phi:       d J_0 / d phi      (F L)                    s_b = F_s L
//   slide delta:     d J_0 / d delta    (F)                      s_b = F_s
// with F_s = Problem::force_scale(), L = Problem::length_scale(): dimensionless, so that a cost
// 1/2 |R|^2 compares across scenes. A held slide (on its stop, KKT) has a zero row.
//
// The Jacobian is the exact tangent stiffness H (models/tangent_model.h), in ambient
// coordinates for Ceres, which applies the manifold's PlusJacobian itself (QuaternionManifold:
// Plus(q, d) = [cos|d|, sin|d| d/|d|] q, omega = 2 d): with P = QuaternionTangentMap and
// P^T P = I / 4, the ambient columns 4 H P^T give back 2 H, the Jacobian in d. At a root H is
// dR/dxi, and J^T R is exact everywhere (the difference, (1/2) [g_q]x on each rotation block,
// annihilates g_q). The Newton phase multiplies back by dq/domega = P(q) (columns omega).
#pragma once

#include <vector>

#include "models/tangent_model.h"

namespace jb {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class WeakFormRows {
 public:
  explicit WeakFormRows(const Problem& problem);
  void Assemble(const VecX& x, bool with_jacobian);
  bool has_jacobian() const { return has_jacobian_; }
  // Whether the rows must be assembled again at the same point (a slide held or released).
  bool stale() const { return stale_; }
  const std::vector<int>& reads(int b) const { return rows_[b].reads; }
  const VecX& residual(int b) const { return rows_[b].r; }
  const RowMatrix& jacobian(int b, int k) const { return rows_[b].J[k]; }
  void set_held(int b, bool held) {
    stale_ = stale_ || rows_[b].held != held;
    rows_[b].held = held;
  }
  bool held(int b) const { return rows_[b].held; }
  long residual_assemblies = 0, jacobian_assemblies = 0;

 private:
  struct Row {
    std::vector<int> reads;  // blocks sharing a term with this one, itself included
    int self = 0;            // index of the block itself in `reads`
    double scale = 1;        // 1 / s_b
    bool held = false;
    VecX r;                     // tangent rows
    std::vector<RowMatrix> J;   // tangent rows x ambient columns, per block read
    std::vector<RowMatrix> Jt;  // tangent rows x tangent columns, per block read
  };
  int Slot(int b, int c) const;
  void ScatterHessian(const SparseMatrix& H);
  void FinishRows(const VecX& x, bool with_jacobian);

  const Problem& problem_;
  TangentModel tangent_;
  std::vector<Row> rows_;
  std::vector<int> block_of_;  // block of each tangent coordinate
  VecX g_;
  SparseMatrix H_;
  bool has_jacobian_ = false, stale_ = true;
};

}  // namespace jb
