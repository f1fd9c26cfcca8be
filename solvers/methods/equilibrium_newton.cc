// SPDX-License-Identifier: MIT
#include "solvers/methods/equilibrium_newton.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "models/chord_retraction.h"
#include "models/energy_model.h"
#include "solvers/methods/weak_form_rows.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

// The Newton step xi (tangent coordinates of Retract: omega for quaternions) at the point where
// `system` was assembled with its Jacobian: J_t xi = -R, J_t = (dR/dx_ambient) dq/domega. A
// held slide keeps its value (identity row, no column). False if J_t is singular.
bool NewtonStep(const Problem& problem, const WeakFormRows& system, const VecX& x, VecX* xi) {
  const auto& blocks = problem.blocks();
  std::vector<Eigen::Triplet<double>> triplets;
  VecX rhs = VecX::Zero(problem.tangent_size());
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Block& rb = blocks[b];
    if (system.held(static_cast<int>(b))) {
      triplets.emplace_back(rb.tangent_offset, rb.tangent_offset, 1.0);
      continue;
    }
    rhs.segment(rb.tangent_offset, rb.tangent_size) = -system.residual(static_cast<int>(b));
    const std::vector<int>& reads = system.reads(static_cast<int>(b));
    for (size_t k = 0; k < reads.size(); ++k) {
      const Block& cb = blocks[reads[k]];
      if (system.held(reads[k])) continue;
      Eigen::MatrixXd J = system.jacobian(static_cast<int>(b), static_cast<int>(k));
      if (cb.kind == BlockKind::kQuaternion) J = J * QuaternionTangentMap(x.data() + cb.offset);
      for (int i = 0; i < J.rows(); ++i)
        for (int j = 0; j < J.cols(); ++j)
          if (J(i, j) != 0)
            triplets.emplace_back(rb.tangent_offset + i, cb.tangent_offset + j, J(i, j));
    }
  }
  Eigen::SparseMatrix<double> Jt(problem.tangent_size(), problem.tangent_size());
  Jt.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(Jt);
  if (lu.info() != Eigen::Success) return false;
  *xi = lu.solve(rhs);
  return lu.info() == Eigen::Success && xi->allFinite();
}

// The active set of the stops (33) at x: a slide on its stop that the energy gradient g pushes
// outward is held (its step is zero and its row dropped: the KKT condition); others are free.
void HoldPushedSlides(const Problem& problem, const VecX& x, const VecX& g, WeakFormRows* system) {
  for (size_t i = 0; i < problem.blocks().size(); ++i) {
    const Block& b = problem.blocks()[i];
    if (b.kind == BlockKind::kSlide)
      system->set_held(static_cast<int>(i), PushedOutward(b, x[b.offset], g[b.tangent_offset]));
  }
}

// Dimensionless size of a tangent step: max |xi_i|, lengths divided by the chain length.
double StepSize(const Problem& problem, const VecX& xi) {
  double s = 0;
  for (const Block& b : problem.blocks()) {
    const double unit = b.kind == BlockKind::kPosition || b.kind == BlockKind::kSlide
                            ? problem.length_scale()
                            : 1.0;
    s = std::max(s, xi.segment(b.tangent_offset, b.tangent_size).lpNorm<Eigen::Infinity>() / unit);
  }
  return s;
}

}  // namespace

// Full Newton steps x <- R(x, xi) (the chord-rotating retraction, models/chord_retraction.h),
// deliberately without a merit function: from a
// stress-free start a large deflection makes the first steps overshoot through the stiff
// (axial, shear) modes, the residual rising by 1e4 before falling (header comment), and any
// monotone acceptance rejects exactly those steps. A watchdog ends the phase when the smallest
// residual seen has not decreased for kWatchdogSteps steps (the one-turn roll-up with the
// helicoidal kinematics first beats its initial residual at step 7, converging at step 13);
// *x is then that best iterate. If all those steps were below kRoundingStep, Newton has
// converged as far as the rounding of the residual allows (about eps EA/h L / F_s: 1.4e-10 for
// two_link_pivot.yaml at N = 32, 1.1e-9 at N = 256; the iterates there differ in the last bits
// and their residuals by +-50%, the best is kept), and no globalisation can do better: the
// phase ends with StopReason::kRoundingFloor.
NewtonResult RunNewton(const Problem& problem, const SolverOptions& options,
                       const ConvergenceMeasure& measure, const Budget& budget,
                       int iterations_before, VecX* x, Report* report) {
  constexpr int kWatchdogSteps = 10;
  constexpr double kRoundingStep = 1e-11;  // measured at the floor: 1e-15 .. 1e-13
  WeakFormRows system(problem);
  const ChordRetraction retraction(problem, measure.tangent().pattern());
  NewtonResult out;
  VecX best = *x;
  double best_r = std::numeric_limits<double>::infinity(), largest_since_best = 0;
  for (int since_best = 0;; ++out.steps) {
    VecX g, xi, next;
    SparseMatrix H;
    const double e = measure.tangent().Assemble(*x, &g, &H);
    const double r = measure.Measure(*x, g, H).residual;
    if (options.record_trajectory) {
      report->residual_trajectory.push_back(r);
      report->energy_trajectory.push_back(e);
    }
    if (options.verbose)
      std::cerr << "  newton " << out.steps << "  energy " << e << "  residual " << r << "\n";
    if (r < best_r) {
      best_r = r;
      best = *x;
      since_best = 0;
      largest_since_best = 0;
    } else {
      ++since_best;
    }
    if (!std::isfinite(r))
      out.stop = StopReason::kNonFinite;
    else if (r <= options.tolerance)
      out.stop = StopReason::kConverged;
    else if (since_best >= kWatchdogSteps)
      out.stop =
          largest_since_best < kRoundingStep ? StopReason::kRoundingFloor : StopReason::kWatchdog;
    else
      out.stop = budget.Check(iterations_before + out.steps);
    if (out.stop != StopReason::kNone) break;
    HoldPushedSlides(problem, *x, g, &system);
    system.Assemble(*x, true);
    if (!NewtonStep(problem, system, *x, &xi)) {
      out.stop = StopReason::kSingularTangent;
      break;
    }
    largest_since_best = std::max(largest_since_best, StepSize(problem, xi));
    retraction.Retract(*x, xi, &next);
    ClampSlides(problem, &next);
    *x = next;
  }
  *x = best;
  out.best_residual = best_r;
  out.residual_assemblies = system.residual_assemblies;
  out.jacobian_assemblies = system.jacobian_assemblies;
  return out;
}

}  // namespace jb
