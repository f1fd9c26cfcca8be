// SPDX-License-Identifier: MIT
#include "solvers/measure/convergence.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/linalg/zero_modes.h"
#include "solvers/measure/force_residual.h"
#include "solvers/stops/slide_stops.h"

namespace jb {

double MaxNorm(const VecX& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

ConvergenceMeasure::ConvergenceMeasure(const Problem& problem)
    : problem_(problem), tangent_(problem), factor_(problem, tangent_.pattern()) {}

ConvergenceMeasure::~ConvergenceMeasure() = default;

ConvergenceReport ConvergenceMeasure::Measure(const VecX& x) const {
  VecX g;
  SparseMatrix H;
  tangent_.Assemble(x, &g, &H);
  return Measure(x, g, H);
}

ConvergenceReport ConvergenceMeasure::Measure(const VecX& x, const VecX& g,
                                              const SparseMatrix& H) const {
  ++num_evaluations;
  ConvergenceReport r;
  r.force_residual = ForceResidual(problem_, x, g);
  if (!g.allFinite()) {
    r.residual = std::numeric_limits<double>::infinity();
    return r;
  }
  const std::vector<int> held = ActiveStops(problem_, x, g);
  if (factor_.Factorize(H, held)) {
    zero_modes_.Find(factor_, FamilyTolerance(H, factor_.scale(), g, held));
    const ZeroModes& zero = zero_modes_.KeepRigidTurns(problem_, x, factor_);
    r.negative_eigenvalues = NegativeEigenvalues(factor_, zero);
    r.zero_eigenvalues = zero.count;
  }
  if (factor_.ok() && factor_.zero_pivots() == 0 && r.negative_eigenvalues == 0) {
    r.tangent_positive_definite = true;
    zero_modes_.ProjectedSolve(factor_, g, &r.correction);
    r.residual = MaxNorm(r.correction);
    if (std::isfinite(r.residual)) return r;
    r.tangent_positive_definite = false;
  }
  r.residual = FallbackCorrection(g, held, &r.correction);
  return r;
}

SparseMatrix ReferenceStiffness(const Problem& problem) {
  AssemblyOptions unloaded = problem.options();
  unloaded.load_factor = 0;
  unloaded.extra_forces.clear();
  const Problem p0(problem.scene(), unloaded);
  const TangentModel t0(p0);
  VecX g0;
  SparseMatrix K;
  t0.Assemble(p0.x_ref(), &g0, &K);
  double dmin = std::numeric_limits<double>::infinity();
  for (const BeamSpec& b : problem.scene().beams) {
    const Section& s = b.section;
    dmin = std::min({dmin, s.EI1, s.EI2, s.GJ});
  }
  const double mu = kMechanismShift * dmin / problem.length_scale();
  const VecX S = TangentScale(problem);
  for (int j = 0; j < K.outerSize(); ++j)  // lower triangle, sorted: (j, j) first
    K.valuePtr()[K.outerIndexPtr()[j]] += mu / (S[j] * S[j]);
  return K;
}

double ConvergenceMeasure::FallbackCorrection(const VecX& g, const std::vector<int>& held,
                                              VecX* c) const {
  if (!fallback_) {
    fallback_matrix_ = ReferenceStiffness(problem_);
    fallback_ = std::make_unique<StiffnessFactor>(problem_, tangent_.pattern());
  }
  if (!fallback_->Factorize(fallback_matrix_, held) || !fallback_->positive_definite())
    return std::numeric_limits<double>::infinity();
  *c = fallback_->SolveScaled(g);
  return MaxNorm(*c);
}

}  // namespace jb
