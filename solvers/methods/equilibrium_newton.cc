// SPDX-License-Identifier: MIT
#include "solvers/methods/equilibrium_newton.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "models/chord_retraction.h"
#include "models/energy_model.h"
#include "solvers/methods/weak_form_rows.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

// J_t = dR/dx_ambient dq/domega in tangent coordinates, compressed columns on a pattern built
// once: every entry of every Jacobian block (b, c), c read by b (explicit zeros kept, so that the
// pattern does not change with the active set), written in place at each step. Column j's rows
// are appended block by block in increasing tangent order, so they come sorted and a step
// writes them in the same order with one cursor per column: no triplets and no conversion
// (together 2.6 times the matrix, the peak of a solve at 6e5 unknowns).
class TangentJacobian {
 public:
  TangentJacobian(const Problem& problem, const WeakFormRows& system) : problem_(problem) {
    const auto& blocks = problem.blocks();
    const int n = problem.tangent_size();
    for (size_t b = 1; b < blocks.size(); ++b)
      if (blocks[b].tangent_offset < blocks[b - 1].tangent_offset)
        throw std::logic_error("TangentJacobian: blocks not in tangent order");
    std::vector<int> outer(n + 1, 0);
    for (size_t b = 0; b < blocks.size(); ++b)
      for (int c : system.reads(static_cast<int>(b)))
        for (int j = 0; j < blocks[c].tangent_size; ++j)
          outer[blocks[c].tangent_offset + j + 1] += blocks[b].tangent_size;
    for (int j = 0; j < n; ++j) outer[j + 1] += outer[j];
    J_.resize(n, n);
    J_.resizeNonZeros(outer[n]);
    std::copy(outer.begin(), outer.end(), J_.outerIndexPtr());
    cursor_.assign(outer.begin(), outer.end() - 1);
    int* inner = J_.innerIndexPtr();
    for (size_t b = 0; b < blocks.size(); ++b)
      for (int c : system.reads(static_cast<int>(b)))
        for (int i = 0; i < blocks[b].tangent_size; ++i)
          for (int j = 0; j < blocks[c].tangent_size; ++j)
            inner[cursor_[blocks[c].tangent_offset + j]++] = blocks[b].tangent_offset + i;
  }

  // The values at the point where `system` was assembled with its Jacobian. A held block's
  // row is the identity (its slide keeps its value) and its column is zero.
  const SparseMatrix& Assemble(const WeakFormRows& system, const VecX& x) {
    const auto& blocks = problem_.blocks();
    std::copy(J_.outerIndexPtr(), J_.outerIndexPtr() + J_.outerSize(), cursor_.begin());
    double* values = J_.valuePtr();
    Eigen::MatrixXd Jq;
    for (size_t b = 0; b < blocks.size(); ++b) {
      const Block& rb = blocks[b];
      const bool row_held = system.held(static_cast<int>(b));
      const std::vector<int>& reads = system.reads(static_cast<int>(b));
      for (size_t k = 0; k < reads.size(); ++k) {
        const Block& cb = blocks[reads[k]];
        const bool zero = row_held || system.held(reads[k]);
        const bool self = reads[k] == static_cast<int>(b);
        const Eigen::MatrixXd* J = nullptr;
        if (!zero) {
          Jq = system.jacobian(static_cast<int>(b), static_cast<int>(k));
          if (cb.kind == BlockKind::kQuaternion)
            Jq = Jq * QuaternionTangentMap(x.data() + cb.offset);
          J = &Jq;
        }
        for (int i = 0; i < rb.tangent_size; ++i)
          for (int j = 0; j < cb.tangent_size; ++j)
            values[cursor_[cb.tangent_offset + j]++] =
                J ? (*J)(i, j) : (row_held && self && i == j ? 1.0 : 0.0);
      }
    }
    return J_;
  }

 private:
  const Problem& problem_;
  SparseMatrix J_;
  std::vector<int> cursor_;
};

// The Newton step xi (tangent coordinates of Retract: omega for quaternions) at the point where
// `system` was assembled with its Jacobian: J_t xi = -R. A held slide keeps its value (identity
// row, no column). False if J_t is singular.
bool NewtonStep(const Problem& problem, const WeakFormRows& system, const VecX& x,
                TangentJacobian* jacobian, VecX* xi) {
  const auto& blocks = problem.blocks();
  VecX rhs = VecX::Zero(problem.tangent_size());
  for (size_t b = 0; b < blocks.size(); ++b)
    if (!system.held(static_cast<int>(b)))
      rhs.segment(blocks[b].tangent_offset, blocks[b].tangent_size) =
          -system.residual(static_cast<int>(b));
  const SparseMatrix& Jt = jacobian->Assemble(system, x);
  // In the chain order J_t is banded (the pattern of models/tangent_model.h); the natural
  // column order keeps the LU inside the band (U to twice its width with row pivoting), where
  // COLAMD's order spread the fill.
  Eigen::SparseLU<SparseMatrix, Eigen::NaturalOrdering<int>> lu;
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
  // The square system with its LU, built on first need (an indefinite tangent).
  std::optional<WeakFormRows> system;
  std::optional<TangentJacobian> jacobian;
  const ChordRetraction retraction(problem, measure.tangent().pattern());
  NewtonResult out;
  FinalMeasure best;  // the iterate of smallest measure, with its measure
  best.x = *x;
  double best_r = std::numeric_limits<double>::infinity(), largest_since_best = 0;
  long tangent_steps = 0;
  VecX g, xi, next;
  SparseMatrix H;
  for (int since_best = 0;; ++out.steps) {
    const double e = measure.tangent().Assemble(*x, &g, &H);
    ConvergenceReport c = measure.Measure(*x, g, H);
    const double r = c.residual;
    if (options.record_trajectory) {
      report->residual_trajectory.push_back(r);
      report->energy_trajectory.push_back(e);
    }
    if (options.verbose)
      std::cerr << "  newton " << out.steps << "  energy " << e << "  residual " << r << "\n";
    if (r < best_r) {
      best_r = r;
      best.x = *x;
      best.energy = e;
      best.report = c;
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
    if (c.tangent_positive_definite) {
      // The weak form's Jacobian in tangent coordinates is the tangent stiffness with its rows
      // divided by s_b (solvers/methods/weak_form_rows.h: 4 s H P^T P = s H), so the Newton
      // step solves H xi = -g on the free coordinates: the measure's own correction, from its
      // band factor (with the same held slides: ActiveStops is PushedOutward). No second
      // assembly, no LU.
      xi = -measure.factor().ToTangent(c.correction);
      ++tangent_steps;
    } else {
      if (!system) {
        system.emplace(problem);
        jacobian.emplace(problem, *system);
      }
      HoldPushedSlides(problem, *x, g, &*system);
      system->Assemble(*x, true);
      if (!NewtonStep(problem, *system, *x, &*jacobian, &xi)) {
        out.stop = StopReason::kSingularTangent;
        break;
      }
    }
    largest_since_best = std::max(largest_since_best, StepSize(problem, xi));
    retraction.Retract(*x, xi, &next);
    ClampSlides(problem, &next);
    *x = next;
  }
  *x = best.x;
  out.best_residual = best_r;
  // A step from the measure's correction assembled the tangent once (the measure's assembly).
  out.residual_assemblies = system ? system->residual_assemblies : 0;
  out.jacobian_assemblies = tangent_steps + (system ? system->jacobian_assemblies : 0);
  if (std::isfinite(best_r))  // Solver::Solve takes it instead of measuring again
    report->final_measure = std::make_shared<const FinalMeasure>(std::move(best));
  return out;
}

}  // namespace jb
