// SPDX-License-Identifier: MIT
#include "solvers/analyses/buckling.h"

#include <cmath>
#include <limits>

#include "models/chord_retraction.h"
#include "models/energy_model.h"
#include "solvers/measure/convergence.h"
#include "solvers/stops/slide_stops.h"

namespace jb {
namespace {

// One point of the fundamental path: equilibrium under lambda * loads (warm-started from *x)
// and the smallest eigenvalue of the reduced Hessian there.
struct LoadPoint {
  double lambda = 0, mu = 0;
  bool ok = false;
  int negative = 0;     // negative pivots of the LDL^T of the reduced tangent (its inertia)
  double mu_floor = 0;  // |mu| below this is a zero: 1e-12 |mu(0)|
  VecX x, mode;         // mode: tangent coordinates
  SparseMatrix H_hat;   // S H S with the held slides as identity rows (StiffnessFactor::matrix)
  std::vector<int> held;
};

// The eigenvalue of H_hat nearest 0 and its eigenvector, by inverse iteration on the factored
// matrix (held coordinates stay 0), started from `start` (the previous mode) when it has the
// right size. The Rayleigh quotient is returned; at the crossing it is the critical eigenvalue.
double NearestEigenvalue(const StiffnessFactor& factor, const std::vector<int>& held,
                         const VecX& start, double scale, VecX* v_hat) {
  const int n = factor.matrix().rows();
  VecX v = start.size() == n ? start : VecX::Ones(n);
  for (int i = 0; i < n; ++i)
    if (start.size() != n) v[i] = 1.0 + 0.1 * std::sin(1.0 + i);  // deterministic, generic
  for (int i : held) v[i] = 0;
  v.normalize();
  // mu = 1 / (v . H_hat^-1 v) for the normalised iterate v: near a crossing the Rayleigh
  // quotient v^T H_hat v is pure rounding (measured: it alternates between 1.4e-11 and 1.7e-11
  // at N = 1024, where |H_hat^-1 v| = 6.5e10), while the solve resolves mu to its relative
  // precision.
  const auto H = factor.matrix().selfadjointView<Eigen::Lower>();
  double mu = v.dot(H * v);
  for (int k = 0; k < 200; ++k) {
    VecX w = factor.SolveScaledRaw(v);
    for (int i : held) w[i] = 0;
    const double vw = v.dot(w), norm = w.norm();
    if (!(norm > 0) || !std::isfinite(norm) || vw == 0) break;
    const double mu_new = 1.0 / vw;
    v = w / norm;
    const double change = std::abs(mu_new - mu);
    mu = mu_new;
    if (k > 2 && change <= 1e-13 * std::max(std::abs(mu), scale)) break;
  }
  *v_hat = v;
  return mu;
}

// Plain Newton steps x <- R(x, -H^-1 g) (models/chord_retraction.h) with the exact tangent (which
// may be indefinite) down to the rounding floor of the convergence measure: the geometric stiffness
// enters H through the stress of the state x, so mu(lambda) is resolved only as well as x(lambda)
// is (with the solver's tolerance 1e-10 alone, a warm start from a load 1e-7 lambda away already
// passes and mu does not move). Succeeds when the measure is below the tolerance and no longer
// decreases (or is below 1e-3 of it); false after 25 steps or a zero pivot.
bool NewtonOnPath(const Problem& problem, const SolverOptions& so, VecX* x,
                  BucklingResult* result) {
  const ConvergenceMeasure measure(problem);
  StiffnessFactor factor(problem, measure.tangent().pattern());
  const ChordRetraction retraction(problem, measure.tangent().pattern());
  VecX g, next, y = *x;
  SparseMatrix H;
  double last = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 25; ++k) {
    measure.tangent().Assemble(y, &g, &H);
    const double r = measure.Measure(y, g, H).residual;
    if (r <= so.tolerance && (r <= 1e-3 * so.tolerance || !(r < 0.5 * last))) {
      if (!(r < last) && k > 0)
        y = *x;  // the last step did not help: keep the one before
      else
        *x = y;
      result->solver_iterations += k;
      return true;
    }
    if (!factor.Factorize(H, ActiveStops(problem, y, g))) return false;
    const VecX step = -factor.ToTangent(factor.SolveScaled(g));
    if (!step.allFinite()) return false;
    if (r <= so.tolerance) *x = y;  // a converged state to fall back on
    last = r;
    retraction.Retract(y, step, &next);
    y.swap(next);
  }
  return false;
}

class Evaluator {
 public:
  Evaluator(const Scene& scene, const Solver& solver, const SolverOptions& so,
            const BucklingOptions& bo, BucklingResult* result)
      : scene_(scene), solver_(solver), so_(WithoutEscape(so)), bo_(bo), result_(result) {}

  // `fallback`: when Newton from the warm start fails, run the solver (off in the refinement of
  // a bracket, where a failure means that the tangent is singular to rounding, and a descent
  // would leave the fundamental path or crawl along the flat mode for its whole budget).
  LoadPoint At(double lambda, VecX x, bool fallback = true) {
    ++result_->evaluations;
    Problem problem(scene_, {bo_.elements_override, lambda});
    if (x.size() != problem.num_parameters()) x = problem.x_ref();
    LoadPoint pt;
    pt.lambda = lambda;
    // Along the fundamental path a warm start is in Newton's basin, and past a bifurcation only
    // Newton stays on the path (an energy-descent solver leaves the saddle for the buckled
    // branch): Newton first when warm-started, the solver otherwise or if Newton fails.
    const bool warm = x.size() == problem.num_parameters() && lambda > 0;
    if (!(warm && NewtonOnPath(problem, so_, &x, result_))) {
      if (warm && !fallback) {
        pt.ok = false;
        return pt;
      }
      const Report r = solver_.Solve(problem, so_, &x);
      result_->solver_iterations += r.iterations;
      pt.ok = r.converged();
      if (!pt.ok)
        result_->message = "equilibrium at lambda = " + std::to_string(lambda) +
                           " did not converge: " + r.BriefReport();
    } else {
      pt.ok = true;
    }
    // The exact sparse tangent, its LDL^T and inertia (Sylvester: the number of negative
    // pivots is the number of negative eigenvalues), and the eigenvalue nearest 0.
    const TangentModel tangent(problem);
    VecX g;
    SparseMatrix H;
    tangent.Assemble(x, &g, &H);
    StiffnessFactor factor(problem, tangent.pattern());
    factor.set_keep_matrix(true);  // pt.H_hat, and the inverse iteration's Rayleigh quotient
    pt.held = ActiveStops(problem, x, g);
    if (!factor.Factorize(H, pt.held)) {
      pt.ok = false;
      result_->message = "the tangent at lambda = " + std::to_string(lambda) + " is singular";
      return pt;
    }
    pt.negative = factor.negative_pivots();
    const VecX start =
        previous_mode_.size() == problem.tangent_size() ? factor.ToScaled(previous_mode_) : VecX();
    VecX v_hat;
    // Resolved relative to the unloaded eigenvalue mu(0): the crossing is found to about
    // 1e-12 lambda_cr.
    pt.mu = NearestEigenvalue(factor, pt.held, start, mu_scale_, &v_hat);
    if (mu_scale_ == 0) mu_scale_ = std::abs(pt.mu);
    pt.mu_floor = 1e-12 * mu_scale_;
    // The bracket follows the inertia: a point past a crossing has mu < 0 even where the
    // eigenvalue nearest 0 is another (positive) one.
    if (pt.negative > 0 && pt.mu > 0) pt.mu = -pt.mu;
    if (pt.negative == 0 && pt.mu < 0) pt.mu = -pt.mu;
    pt.mode = factor.ToTangent(v_hat);
    previous_mode_ = pt.mode;
    pt.H_hat = factor.matrix();
    pt.x = x;
    return pt;
  }

 private:
  const Scene& scene_;
  const Solver& solver_;
  // The fundamental path, stable or not: no escape from a saddle (solvers/saddle_escape.h),
  // which past lambda_cr would measure mu on the buckled branch.
  static SolverOptions WithoutEscape(SolverOptions o) {
    o.escape_saddles = false;
    return o;
  }
  const SolverOptions so_;
  const BucklingOptions& bo_;
  BucklingResult* result_;
  VecX previous_mode_;
  double mu_scale_ = 0;
};

// Linearised buckling: H(lambda) ~ H0 + lambda H1; the smallest positive lambda with
// det(H0 + lambda H1) = 0 is 1 / nu, nu the largest eigenvalue of -H1 v = nu H0 v (H0 positive
// definite), by power iteration on H0^-1 (-H1) with the sparse LDL^T of H0 (scaled coordinates:
// a congruence, the same lambda).
double LinearEstimate(const Problem& p0, const LoadPoint& a, const LoadPoint& b,
                      VecX* mode = nullptr) {
  if (a.held != b.held || a.H_hat.nonZeros() != b.H_hat.nonZeros()) return 0;
  StiffnessFactor factor(p0, a.H_hat);
  // H_hat is already scaled: factor it with unit scale by undoing S (Factorize scales).
  const VecX S = factor.scale();
  SparseMatrix H0 = a.H_hat;
  for (int j = 0; j < H0.outerSize(); ++j)
    for (int k = H0.outerIndexPtr()[j]; k < H0.outerIndexPtr()[j + 1]; ++k)
      H0.valuePtr()[k] /= S[H0.innerIndexPtr()[k]] * S[j];
  if (!factor.Factorize(H0, a.held) || !factor.positive_definite()) return 0;
  const SparseMatrix H1 = (b.H_hat - a.H_hat) / b.lambda;
  const auto H1s = H1.selfadjointView<Eigen::Lower>();
  const auto H0s = a.H_hat.selfadjointView<Eigen::Lower>();
  const int n = a.H_hat.rows();
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = 1.0 + 0.1 * std::sin(1.0 + i);
  for (int i : a.held) v[i] = 0;
  double nu = 0;
  for (int k = 0; k < 500; ++k) {
    VecX w = factor.SolveScaledRaw(-(H1s * v));
    for (int i : a.held) w[i] = 0;
    const double norm = w.norm();
    if (!(norm > 0) || !std::isfinite(norm)) return 0;
    v = w / norm;
    const double nu_new = -v.dot(H1s * v) / v.dot(H0s * v);
    const bool done = k > 2 && std::abs(nu_new - nu) <= 1e-13 * std::abs(nu_new);
    nu = nu_new;
    if (done) break;
  }
  if (mode && nu > 0) {
    *mode = factor.ToTangent(v);
    *mode /= mode->lpNorm<Eigen::Infinity>();
  }
  return nu > 0 ? 1.0 / nu : 0;
}

}  // namespace

LinearBuckling EstimateLinearBuckling(const Scene& scene, const Solver& solver,
                                      const SolverOptions& so, const BucklingOptions& bo) {
  BucklingResult scratch;
  Evaluator ev(scene, solver, so, bo, &scratch);
  LinearBuckling lb;
  const LoadPoint p0 = ev.At(0.0, VecX());
  const LoadPoint p1 = ev.At(1e-3, p0.x);
  const Problem problem(scene, {bo.elements_override, 0.0});
  lb.lambda = LinearEstimate(problem, p0, p1, &lb.mode_tangent);
  // p1 may miss a tolerance meant for the full load (the residual is relative to the load);
  // H(lambda) is only differentiated there.
  lb.ok = p0.ok && lb.lambda > 0;
  return lb;
}

BucklingResult FindCriticalLoad(const Scene& scene, const Solver& solver, const SolverOptions& so,
                                const BucklingOptions& bo) {
  BucklingResult res;
  Evaluator ev(scene, solver, so, bo, &res);
  LoadPoint p0 = ev.At(0.0, VecX());
  if (!(p0.mu > 0) || p0.negative > 0) {
    res.message =
        "the reduced Hessian is not positive definite without load (mu = " + std::to_string(p0.mu) +
        "): the scene has a free mechanism";
    return res;
  }
  LoadPoint p1 = ev.At(1e-3, p0.x);
  const Problem problem(scene, {bo.elements_override, 0.0});
  res.linear_estimate = LinearEstimate(problem, p0, p1);
  double step = res.linear_estimate > 0 ? 0.5 * res.linear_estimate : 1.0;
  // March until mu changes sign (steps grow by 1.5 when the estimate was too small).
  LoadPoint lo = p1, hi;
  bool bracketed = false;
  double lambda = res.linear_estimate > 0 ? 0.9 * res.linear_estimate : step;
  while (res.evaluations < bo.max_evaluations && lambda < bo.lambda_max) {
    LoadPoint p = ev.At(lambda, lo.x);
    if (!p.ok) return res;
    if (p.mu <= 0) {
      hi = p;
      bracketed = true;
      break;
    }
    lo = p;
    lambda = res.linear_estimate > 0 && lambda < res.linear_estimate ? 1.1 * res.linear_estimate
                                                                     : lambda + (step *= 1.5);
  }
  if (!bracketed) {
    if (res.message.empty()) res.message = "no sign change of the smallest eigenvalue found";
    return res;
  }
  // Illinois method on mu(lambda).
  res.message.clear();
  double fl = lo.mu, fh = hi.mu;
  int side = 0;
  LoadPoint best = hi;
  while (res.evaluations < bo.max_evaluations &&
         hi.lambda - lo.lambda > bo.relative_tolerance * hi.lambda) {
    const double l = (lo.lambda * fh - hi.lambda * fl) / (fh - fl);
    LoadPoint p = ev.At(l, lo.x, false);
    if (!p.ok) {
      // So near the crossing that the straight path's equilibrium cannot be resolved (the
      // Newton correction along the mode is g.v / mu with mu ~ 1e-11 mu(0)): the secant point
      // l of the bracket is the estimate, as accurate as the bracket [lo, hi] allows.
      best = std::abs(lo.mu) < std::abs(hi.mu) ? lo : hi;
      best.lambda = l;
      best.mu = 0;
      res.message = "resolved to the bracket [" + std::to_string(lo.lambda) + ", " +
                    std::to_string(hi.lambda) + "]: the tangent at lambda = " + std::to_string(l) +
                    " is singular to rounding";
      break;
    }
    best = p;
    if (p.mu > 0) {
      lo = p;
      fl = p.mu;
      if (side == -1) fh *= 0.5;
      side = -1;
    } else {
      hi = p;
      fh = p.mu;
      if (side == +1) fl *= 0.5;
      side = +1;
    }
    if (std::abs(p.mu) <= p.mu_floor) break;  // a zero of mu to 1e-12 of its unloaded value
  }
  res.found = true;
  res.lambda_cr = best.lambda;
  res.smallest_eigenvalue = best.mu;
  res.mode_tangent = best.mode / best.mode.lpNorm<Eigen::Infinity>();
  res.x_cr = best.x;
  return res;
}

nlohmann::json BucklingToJson(const Scene& scene, const BucklingOptions& options,
                              const BucklingResult& r) {
  nlohmann::json j;
  j["scene"] = scene.name;
  j["file"] = scene.file;
  j["found"] = r.found;
  j["message"] = r.message;
  j["critical_load_factor"] = r.found ? nlohmann::json(r.lambda_cr) : nlohmann::json(nullptr);
  j["linear_estimate"] = r.linear_estimate;
  j["smallest_eigenvalue"] = r.smallest_eigenvalue;
  j["evaluations"] = r.evaluations;
  j["solver_iterations"] = r.solver_iterations;
  if (!r.found) return j;
  Problem p(scene, {options.elements_override, r.lambda_cr});
  nlohmann::json beams = nlohmann::json::array();
  for (size_t b = 0; b < p.beams().size(); ++b) {
    const BeamLayout& bl = p.beams()[b];
    nlohmann::json dr = nlohmann::json::array(), om = nlohmann::json::array();
    for (int n = 1; n <= bl.elements; ++n) {
      const Block& rb = p.blocks()[bl.PositionBlock(n)];
      const Block& qb = p.blocks()[bl.QuaternionBlock(n)];
      const VecX& m = r.mode_tangent;
      dr.push_back({m[rb.tangent_offset], m[rb.tangent_offset + 1], m[rb.tangent_offset + 2]});
      om.push_back({m[qb.tangent_offset], m[qb.tangent_offset + 1], m[qb.tangent_offset + 2]});
    }
    beams.push_back({{"id", scene.beams[b].id}, {"dr", dr}, {"omega", om}});
  }
  nlohmann::json joints = nlohmann::json::array();
  for (int k = 0; k < p.num_joints(); ++k) {
    nlohmann::json c = nlohmann::json::array();
    for (int blk : p.joint_layout(k).coord_blocks)  // every tangent coordinate
      for (int i = 0; i < p.blocks()[blk].tangent_size; ++i)
        c.push_back(r.mode_tangent[p.blocks()[blk].tangent_offset + i]);
    joints.push_back(c);
  }
  j["mode"] = {{"beams", beams},
               {"joints", joints},
               {"note",
                "nodes 1..N of each beam: dr (position) and omega (spatial rotation "
                "vector), scaled to unit max-norm"}};
  return j;
}

}  // namespace jb
