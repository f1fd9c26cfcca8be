// SPDX-License-Identifier: MIT
// The energy J_0 of an assembled problem and its Riemannian gradient in tangent coordinates
// (models/problem.h): the one evaluator that every solver, the shared equilibrium residual and
// the tests use. J_0 is measured from the reference configuration (J_0(x_ref) = 0).
#pragma once

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

#include "models/problem.h"

namespace jb {

class EnergyModel {
 public:
  explicit EnergyModel(const Problem& problem);

  const Problem& problem() const { return problem_; }
  // J_0(x).
  double Energy(const VecX& x) const;
  // J_0(x) and its gradient: d/dr (force imbalance, F), d/domega for the spatial rotation
  // vector omega of q <- exp(omega) q (moment imbalance, F L), d/dphi (F L), d/ddelta (F).
  double Gradient(const VecX& x, VecX* gradient) const;
  // Energy of each term at x, without the reference offset (for diagnostics and tests).
  double RawEnergy(const VecX& x) const;

  mutable long num_energy_evaluations = 0;
  mutable long num_gradient_evaluations = 0;

 private:
  void TermParameters(int t, const VecX& x, const double** params) const;

  const Problem& problem_;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  double offset_ = 0;
};

// d q / d omega (4 x 3) of q <- exp(omega) q at omega = 0: dq = 1/2 (0, omega) q.
Eigen::Matrix<double, 4, 3> QuaternionTangentMap(const double* q);

}  // namespace jb
