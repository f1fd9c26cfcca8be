// SPDX-License-Identifier: MIT
#include "solvers/methods/trust_region.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "models/chord_retraction.h"
#include "solvers/linalg/scaling.h"
#include "solvers/linalg/zero_modes.h"
#include "solvers/measure/convergence.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

// The iterate's linearisation in the dimensionless coordinates of solvers/linalg/scaling.h.
struct Linearisation {
  double energy = 0;
  VecX g;      // tangent gradient
  VecX g_hat;  // S g, held coordinates zeroed
  // K + C, lower triangle, tangent coordinates: the tangent stiffness K plus the chord
  // retraction's curvature C, the step's model. One matrix: the measure, which wants K, takes
  // C out and puts it back: one rounding per entry of the rotation blocks, of a C that
  // vanishes with the force imbalance at the (near-equilibrium) states measured; a copy of K
  // was 68 MB at 6e5 unknowns.
  SparseMatrix H;
  std::vector<int> held;  // tangent indices of the held slides
  // Scratch vectors of the tangent size, sized once (no allocation per iteration; measured by
  // bench/micro/allocation_benchmark.cc).
  mutable VecX scaled, product;
  mutable ZeroModeFinder zero_modes;  // where H is not positive definite
};

double ModelDecrease(const Linearisation& l, const VecX& scale, const VecX& p) {
  // H_hat p = S H S p, held coordinates zeroed.
  l.scaled = scale.cwiseProduct(p);
  l.product.noalias() = l.H.selfadjointView<Eigen::Lower>() * l.scaled;
  l.product.array() *= scale.array();
  for (int i : l.held) l.product[i] = 0;
  return l.g_hat.dot(p) + 0.5 * p.dot(l.product);
}

struct Step {
  VecX p;               // dimensionless
  bool newton = false;  // the unshifted Newton step of a positive definite H
  // H_hat p = -g_hat: the solve of a positive definite H, neither projected off zero modes nor
  // shortened. The model decrease is then g_hat.p / 2, without the product H_hat p.
  bool exact = false;
};

// The model decrease g_hat.p + p.H_hat p / 2 of a step; for an exact Newton step
// (H_hat p = -g_hat) that is g_hat.p / 2, the same to rounding, without the product with H
// (IterationPart/product: 39 of 700 us per iteration at N = 1024).
double PredictedDecrease(const Linearisation& l, const VecX& scale, const Step& s) {
  return s.exact ? 0.5 * l.g_hat.dot(s.p) : ModelDecrease(l, scale, s.p);
}

// The most negative mode of the factored (shifted) matrix, by inverse iteration.
VecX NegativeMode(const StiffnessFactor& f, const Linearisation& l, const VecX& scale) {
  VecX v = VecX::Ones(l.g.size());
  for (int i = 0; i < v.size(); ++i) v[i] = std::sin(1.0 + 7.0 * i);  // fixed, generic start
  for (int i : l.held) v[i] = 0;
  for (int it = 0; it < 4; ++it) {
    v = f.SolveScaled(scale.cwiseInverse().cwiseProduct(v));  // (H_hat + lambda)^-1 v
    const double n = v.norm();
    if (!(n > 0) || !std::isfinite(n)) break;
    v /= n;
  }
  return v;
}

// Trust-region subproblem by shifted factorisations (header, step 3).
double Norm(const VecX& w, const VecX& p) { return std::sqrt(p.dot(w.cwiseProduct(p))); }
// Norm(w^-1, p), the dual norm, without a temporary.
double DualNorm(const VecX& w, const VecX& p) {
  double s = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) s += p[i] * p[i] / w[i];
  return std::sqrt(s);
}

Step Subproblem(const Linearisation& l, const VecX& scale, const VecX& w, double radius,
                StiffnessFactor* f) {
  const double gnorm = DualNorm(w, l.g_hat);
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  double lambda = std::max(gnorm / radius, 1e-300);
  VecX best, wp, z;
  double best_lambda = -1;
  for (int it = 0; it < 60; ++it) {
    f->Factorize(l.H, l.held, lambda);
    double newton = -1;  // the secular equation's Newton shift, if there is one
    if (!f->positive_definite()) {
      lo = lambda;
    } else {
      const VecX p = -f->SolveScaled(l.g);
      const double n = Norm(w, p);
      if (n <= radius) {
        best = p;
        best_lambda = lambda;
        hi = lambda;
        if (n >= 0.5 * radius) break;
      } else {
        lo = lambda;
      }
      // Newton's step on 1/|p(lambda)| = 1/target, nearly linear in lambda (More and Sorensen
      // 1983), aimed inside the window [Delta / 2, Delta]: d|p|^2/d lambda = -2 p.W z with
      // z = (H + lambda W)^-1 W p, one more solve with the same factor.
      const double target = 0.75 * radius;
      if (std::isfinite(hi) && hi <= lo * 1.0001) break;  // the bracket closed: no shift needed
      wp = w.cwiseProduct(p);  // held coordinates: p and so W p are 0 there
      f->SolveScaledRaw(wp, &z);
      const double pwz = wp.dot(z);
      if (pwz > 0 && std::isfinite(pwz)) newton = lambda + (n * n / pwz) * (n - target) / target;
    }
    if (std::isfinite(hi) && hi <= lo * 1.0001) break;
    // The Newton shift where it falls strictly inside the bracket (lo, hi); else the bracket is
    // widened tenfold or bisected in the logarithm.
    if (newton > lo && newton < hi)
      lambda = newton;
    else
      lambda = std::isfinite(hi) ? std::sqrt(std::max(lo, hi * 1e-12) * hi) : lambda * 10;
  }
  Step s;
  if (best_lambda < 0) {  // no shift gave a step inside: the gradient direction, scaled
    s.p = -w.cwiseInverse().cwiseProduct(l.g_hat) * (radius / std::max(gnorm, 1e-300));
    return s;
  }
  s.p = best;
  if (Norm(w, s.p) < 0.5 * radius && lo > 0) {
    // The hard case: complete the step to the boundary along the negative mode.
    f->Factorize(l.H, l.held, best_lambda);
    VecX v = NegativeMode(*f, l, scale);
    v /= Norm(w, v);
    const double pv = s.p.dot(w.cwiseProduct(v)), pp = Norm(w, s.p) * Norm(w, s.p);
    const double r2 = radius * radius;
    double tau = -pv + std::sqrt(std::max(0.0, pv * pv + r2 - pp));
    VecX a = s.p + tau * v;
    tau = -pv - std::sqrt(std::max(0.0, pv * pv + r2 - pp));
    VecX b = s.p + tau * v;
    s.p = ModelDecrease(l, scale, a) <= ModelDecrease(l, scale, b) ? a : b;
  }
  return s;
}

// The Newton step -H_hat^-1 g_hat of the factored H into s->p, when H is positive definite or
// positive definite on the complement of rounding-zero modes (solvers/linalg/zero_modes.h: a family
// of equilibria; the step is then the one orthogonal to the family). False at a saddle.
bool NewtonStep(const Problem& problem, const VecX& x, const StiffnessFactor& f,
                const Linearisation& l, const VecX& scale, Step* s) {
  s->newton = s->exact = false;
  if (f.positive_definite()) {
    f.SolveScaled(l.g, &s->p);
    s->exact = true;
  } else {
    if (!f.ok() || f.zero_pivots() > 0 || f.negative_pivots() > kMaxZeroModes) return false;
    // FamilyTolerance with the held slides' components zeroed: |g_hat| = |S g| off the stops.
    l.zero_modes.Find(f, ZeroTolerance(l.H, scale) + l.g_hat.norm());
    const ZeroModes& z = l.zero_modes.KeepRigidTurns(problem, x, f);
    if (NegativeEigenvalues(f, z) != 0) return false;
    l.zero_modes.ProjectedSolve(f, l.g, &s->p);
  }
  s->p = -s->p;
  s->newton = true;
  return true;
}

void Linearise(const Problem& problem, const TangentModel& tangent,
               const ChordRetraction& retraction, const VecX& x, const VecX& scale,
               Linearisation* l) {
  l->energy = tangent.Assemble(x, &l->g, &l->H);
  retraction.AddCurvature(x, l->g, &l->H);
  l->held = ActiveStops(problem, x, l->g);
  l->g_hat = scale.cwiseProduct(l->g);
  for (int i : l->held) l->g_hat[i] = 0;
}

}  // namespace

TrustRegionResult RunTrustRegion(const Problem& problem, const SolverOptions& options,
                                 const TrustRegionSettings& settings, const Budget& budget,
                                 int iterations_before, VecX* x, Report* report,
                                 const ConvergenceMeasure* measure) {
  std::optional<ConvergenceMeasure> own;
  const ConvergenceMeasure& conv = measure ? *measure : own.emplace(problem);
  const TangentModel& tangent = conv.tangent();  // one tangent model for the steps and the stop
  const long hessians_before = tangent.num_hessian_evaluations;  // a shared model's earlier count
  const ChordRetraction retraction(problem, tangent.pattern());
  const long energies_before = tangent.num_energy_evaluations;
  StiffnessFactor& factor = conv.factor();  // shared with the measure (refactored after it)
  const VecX& scale = factor.scale();       // TangentScale(problem), held once by the factor
  const VecX w = MeshWeights(problem);
  factor.set_shift_weights(w);
  ClampSlides(problem, x);
  TrustRegionResult out;
  double radius = settings.initial_radius;
  Linearisation l;
  // The last convergence measure taken, handed to Solver::Solve (Report::final_measure), which
  // uses it only if the state returned is the one it was taken at.
  FinalMeasure last_measure;
  bool measured = false;
  VecX trial(x->size()), tangent_step(problem.tangent_size()), g_trial;
  std::vector<int> held_x;  // x's held slides while l is the trial point's
  Step step;
  Linearise(problem, tangent, retraction, *x, scale, &l);
  bool last_newton = false;
  for (;;) {
    factor.Factorize(l.H, l.held);
    // +inf where there is no Newton correction to measure (H or K not positive definite): not a
    // NaN, which would hide a real non-finite value among the iterates.
    const double kNone = std::numeric_limits<double>::infinity();
    double measure = kNone;
    if (NewtonStep(problem, *x, factor, l, scale, &step)) measure = MaxNorm(step.p);
    // The step is Newton's for H + C (the chord retraction's curvature); the stop is decided by
    // the convergence measure itself (K alone), as Solver::Solve reports it.
    // At a saddle (K indefinite) the measure falls back on the reference stiffness and can be
    // small: newton-rtr, an energy descent, does not stop there but follows the negative
    // curvature (the extremes suite: a chain compressed beyond buckling stayed straight).
    if (measure <= std::max(10 * options.tolerance, settings.handoff)) {
      retraction.AddCurvature(*x, l.g, &l.H, -1.0);  // K
      last_measure.report = conv.Measure(*x, l.g, l.H);
      retraction.AddCurvature(*x, l.g, &l.H);  // K + C again
      last_measure.x = *x;  // same size every time: no allocation after the first
      last_measure.energy = l.energy;
      measured = true;
      measure =
          last_measure.report.tangent_positive_definite ? last_measure.report.residual : kNone;
    }
    if (options.record_trajectory) {
      report->residual_trajectory.push_back(measure);
      report->energy_trajectory.push_back(l.energy);
    }
    if (options.verbose) {
      std::cerr << "  rtr " << out.iterations << "  energy " << l.energy << "  newton correction ";
      if (measure == kNone)
        std::cerr << "none (not positive definite)";
      else
        std::cerr << measure;
      std::cerr << "  radius " << radius << "\n";
    }
    if (measure <= options.tolerance ||
        (settings.handoff > 0 && last_newton && measure <= settings.handoff)) {
      out.stop = measure <= options.tolerance ? StopReason::kConverged : StopReason::kHandoff;
      break;
    }
    if (!l.g.allFinite()) {
      out.stop = StopReason::kNonFinite;
      break;
    }
    if ((out.stop = budget.Check(iterations_before + out.iterations)) != StopReason::kNone) break;
    if (!step.newton || Norm(w, step.p) > radius) step = Subproblem(l, scale, w, radius, &factor);
    for (std::vector<int> blocked = BlockedSlides(problem, *x, step.p, l.held); !blocked.empty();
         blocked = BlockedSlides(problem, *x, step.p, l.held)) {
      for (int i : blocked) {
        l.held.push_back(i);
        l.g_hat[i] = 0;
      }
      factor.Factorize(l.H, l.held);
      NewtonStep(problem, *x, factor, l, scale, &step);
      if (!step.newton || Norm(w, step.p) > radius) step = Subproblem(l, scale, w, radius, &factor);
    }
    if (!step.p.allFinite() || std::isnan(measure)) {  // a bug, reported as such
      out.stop = StopReason::kNonFinite;
      break;
    }
    const double alpha = FractionToBoundary(problem, *x, scale, step.p);
    if (alpha < 1) {
      step.p *= alpha;
      step.newton = step.exact = false;
    }
    const double predicted = PredictedDecrease(l, scale, step);
    tangent_step = scale.cwiseProduct(step.p);
    retraction.Retract(*x, tangent_step, &trial);
    ClampSlides(problem, &trial);
    // After an accepted Newton step a Newton step is, but for rare exceptions, accepted too:
    // the trial point is then linearised at once and its energy read off the assembly, instead
    // of an energy pass before the same assembly (IterationPart/energy: 42 of 711 us at
    // N = 1024). A rejected trial point costs a linearisation at x again.
    const bool linearise_trial = step.newton && last_newton;
    const double e_x = l.energy;
    const double gnorm_x = linearise_trial ? DualNorm(w, l.g_hat) : 0;  // else computed below
    double e_trial;
    if (linearise_trial) {
      held_x.swap(l.held);  // x's held slides, for the gradient test below
      Linearise(problem, tangent, retraction, trial, scale, &l);
      e_trial = l.energy;
    } else {
      e_trial = tangent.Energy(trial);  // no per-term cost objects: a lean pass
    }
    const std::vector<int>& held = linearise_trial ? held_x : l.held;
    // The rounding of J_0 (header, step 4): a sum of terms that nearly cancel (stored energy
    // against the work of the loads) is resolved to a few eps times their size, F_s L.
    const double resolution = 1024 * std::numeric_limits<double>::epsilon() *
                              std::max({std::abs(e_x), std::abs(e_trial),
                                        problem.force_scale() * problem.length_scale()});
    const double rho = (e_trial - e_x) / predicted;
    const bool noise = std::abs(predicted) < resolution;
    bool accept = std::isfinite(e_trial) && (noise ? step.newton : predicted < 0 && rho > 0.1);
    if (!accept && noise && e_trial <= e_x + resolution) {
      // Within the rounding of J_0 the energy cannot rank a step that is not Newton's, as near a
      // family of equilibria (a buckled isotropic column turning its plane), whose neutral mode
      // has a curvature of the size of the gradient, so that H is indefinite until the very
      // end: the step is accepted if it lowers the gradient's dual norm (else the radius would
      // shrink to collapse one step away from the family).
      if (linearise_trial)
        g_trial = l.g;
      else
        tangent.Gradient(trial, &g_trial);
      g_trial.array() *= scale.array();
      for (int i : held) g_trial[i] = 0;
      accept = g_trial.allFinite() &&
               DualNorm(w, g_trial) < (linearise_trial ? gnorm_x : DualNorm(w, l.g_hat));
    }
    const double pnorm = Norm(w, step.p);
    if (!accept || (!noise && !(rho >= 0.25)))
      radius = 0.25 * pnorm;
    else if (!noise && rho > 0.75 && pnorm >= 0.49 * radius)
      radius = std::min(2 * radius, settings.max_radius);
    ++out.iterations;
    last_newton = accept && step.newton;
    if (accept) {
      *x = trial;
      if (!linearise_trial) Linearise(problem, tangent, retraction, *x, scale, &l);
    } else if (linearise_trial) {  // back to x, with the slides held there (blocked ones too)
      Linearise(problem, tangent, retraction, *x, scale, &l);
      l.held.swap(held_x);
      for (int i : l.held) l.g_hat[i] = 0;
    }
    if (radius < 1e-15) {
      out.stop = StopReason::kTrustRegionCollapsed;
      break;
    }
  }
  report->energy_evaluations += tangent.num_energy_evaluations - energies_before;
  report->gradient_evaluations += tangent.num_hessian_evaluations - hessians_before;
  report->jacobian_evaluations += tangent.num_hessian_evaluations - hessians_before;
  if (measured)
    report->final_measure = std::make_shared<const FinalMeasure>(std::move(last_measure));
  return out;
}

}  // namespace jb
