// SPDX-License-Identifier: MIT
#include "solvers/buckling.h"

#include "solvers/convergence.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "models/energy_model.h"
#include "solvers/hessian.h"

namespace jb {
namespace {

// One point of the fundamental path: equilibrium under lambda * loads (warm-started from *x)
// and the smallest eigenvalue of the reduced Hessian there.
struct LoadPoint {
  double lambda = 0, mu = 0;
  bool ok = false;
  VecX x, mode;
  Eigen::MatrixXd H;
  std::vector<int> index;
};

// Plain Newton steps x <- Retract(x, -H^-1 g) with the exact tangent (which may be indefinite)
// until the convergence measure is below the tolerance; false after 25 steps or a zero pivot.
bool NewtonOnPath(const Problem& problem, const SolverOptions& so, VecX* x,
                  BucklingResult* result) {
  const ConvergenceMeasure measure(problem);
  StiffnessFactor factor(problem, measure.tangent().pattern());
  VecX g, next, y = *x;
  SparseMatrix H;
  for (int k = 0; k < 25; ++k) {
    measure.tangent().Assemble(y, &g, &H);
    if (measure.Measure(y, g, H).residual <= so.tolerance) {
      *x = y;
      result->solver_iterations += k;
      return true;
    }
    if (!factor.Factorize(H, ActiveStops(problem, y, g))) return false;
    const VecX step = -factor.ToTangent(factor.SolveScaled(g));
    if (!step.allFinite()) return false;
    Retract(problem, y, step, &next);
    y.swap(next);
  }
  return false;
}

class Evaluator {
 public:
  Evaluator(const Scene& scene, const Solver& solver, const SolverOptions& so,
            const BucklingOptions& bo, BucklingResult* result)
      : scene_(scene), solver_(solver), so_(so), bo_(bo), result_(result) {}

  LoadPoint At(double lambda, VecX x) {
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
      const Report r = solver_.Solve(problem, so_, &x);
      result_->solver_iterations += r.iterations;
      pt.ok = r.converged();
      if (!pt.ok) result_->message = "equilibrium at lambda = " + std::to_string(lambda) +
                                     " did not converge: " + r.BriefReport();
    } else {
      pt.ok = true;
    }
    const ReducedHessian rh = ComputeReducedHessian(problem, x);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(rh.H);
    pt.mu = eig.eigenvalues()[0];
    pt.mode = VecX::Zero(problem.tangent_size());
    for (size_t i = 0; i < rh.index.size(); ++i) pt.mode[rh.index[i]] = eig.eigenvectors()(i, 0);
    pt.H = rh.H;
    pt.index = rh.index;
    pt.x = x;
    return pt;
  }

 private:
  const Scene& scene_;
  const Solver& solver_;
  const SolverOptions& so_;
  const BucklingOptions& bo_;
  BucklingResult* result_;
};

// Linearised buckling: H(lambda) ~ H0 + lambda H1; the smallest positive lambda with
// det(H0 + lambda H1) = 0 is 1 / (largest eigenvalue of L^-1 (-H1) L^-T), H0 = L L^T.
double LinearEstimate(const LoadPoint& p0, const LoadPoint& p1, VecX* mode = nullptr) {
  if (p0.index != p1.index) return 0;
  Eigen::LLT<Eigen::MatrixXd> llt(p0.H);
  if (llt.info() != Eigen::Success) return 0;
  const Eigen::MatrixXd H1 = (p1.H - p0.H) / p1.lambda;
  const Eigen::MatrixXd Linv = llt.matrixL().solve(
      Eigen::MatrixXd::Identity(p0.H.rows(), p0.H.cols()));
  const Eigen::MatrixXd A = -(Linv * H1 * Linv.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
  const int k = static_cast<int>(eig.eigenvalues().size()) - 1;  // ascending order
  const double nu = eig.eigenvalues()[k];
  if (mode && nu > 0) {  // A y = nu y with y = L^T v
    const VecX v = llt.matrixU().solve(VecX(eig.eigenvectors().col(k)));
    *mode = VecX::Zero(p0.mode.size());
    for (size_t i = 0; i < p0.index.size(); ++i) (*mode)[p0.index[i]] = v[i];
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
  lb.lambda = LinearEstimate(p0, p1, &lb.mode_tangent);
  // p1 may miss a tolerance meant for the full load (the residual is relative to the load);
  // H(lambda) is only differentiated there.
  lb.ok = p0.ok && lb.lambda > 0;
  return lb;
}

BucklingResult FindCriticalLoad(const Scene& scene, const Solver& solver,
                                const SolverOptions& so, const BucklingOptions& bo) {
  BucklingResult res;
  Evaluator ev(scene, solver, so, bo, &res);
  LoadPoint p0 = ev.At(0.0, VecX());
  if (!(p0.mu > 0)) {
    res.message = "the reduced Hessian is not positive definite without load (mu = " +
                  std::to_string(p0.mu) + "): the scene has a free mechanism";
    return res;
  }
  LoadPoint p1 = ev.At(1e-3, p0.x);
  res.linear_estimate = LinearEstimate(p0, p1);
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
    lambda = res.linear_estimate > 0 && lambda < res.linear_estimate
                 ? 1.1 * res.linear_estimate
                 : lambda + (step *= 1.5);
  }
  if (!bracketed) {
    if (res.message.empty()) res.message = "no sign change of the smallest eigenvalue found";
    return res;
  }
  // Illinois method on mu(lambda).
  double fl = lo.mu, fh = hi.mu;
  int side = 0;
  LoadPoint best = hi;
  while (res.evaluations < bo.max_evaluations &&
         hi.lambda - lo.lambda > bo.relative_tolerance * hi.lambda) {
    const double l = (lo.lambda * fh - hi.lambda * fl) / (fh - fl);
    LoadPoint p = ev.At(l, lo.x);
    if (!p.ok) return res;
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
    if (std::abs(p.mu) == 0) break;
  }
  res.found = true;
  res.message.clear();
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
    for (int blk : p.joint_layout(k).coord_blocks)
      c.push_back(r.mode_tangent[p.blocks()[blk].tangent_offset]);
    joints.push_back(c);
  }
  j["mode"] = {{"beams", beams}, {"joints", joints},
               {"note", "nodes 1..N of each beam: dr (position) and omega (spatial rotation "
                        "vector), scaled to unit max-norm"}};
  return j;
}

}  // namespace jb
