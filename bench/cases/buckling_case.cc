// SPDX-License-Identifier: MIT
// Buckling cases: the critical load factor of a compressed clamped column (jointbench critical)
// against its exact value for this model.
//
// Reissner column (derived here from the linearised equations (7) with (6)): a clamped-free
// column under a dead compressive tip load P stays straight with N = -P, v3 = 1 - P/EA. A small
// rotation theta about the bending director gives the shear force Q = P theta in the section
// and r'_y = theta (1 - P/EA + P/GA), so m' + r' x n = 0 reads
//   EI theta'' + P (1 - P/EA + P/GA) theta = 0,  theta(0) = 0, theta'(L) = 0,
// hence P (1 - P/EA + P/GA) = pi^2 EI / (4 L^2): the shear flexibility lowers the critical
// load (Haringx's form), the axial one raises it; with EA = GA it is Euler's pi^2 EI/(4 L^2).
// Spring-hinged column: a pivot spring kappa at s = a; with lambda^2 = P'/EI,
// P' = P (1 - P/EA + P/GA), the first root of
//   cos(lambda L) = (EI lambda / kappa) cos(lambda a) sin(lambda (L - a))
// (root-spring limit a -> 0: lambda L tan(lambda L) = kappa L / EI).
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>

#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"
#include "solvers/analyses/buckling.h"
#include "solvers/analyses/extrapolation.h"

namespace jb {
namespace {

struct ColumnSpec {
  std::string name;
  double EA, GA, EI = 1.0, L = 1.0;
  double hinge_at = -1;  // a / L of the pivot spring, < 0: none
  double kappa = 0;
};

// First root of f on (lo, hi) with f(lo) > 0 > f(hi), by bisection to machine precision.
double Bisect(const std::function<double(double)>& f, double lo, double hi) {
  for (int i = 0; i < 200 && hi - lo > 1e-16 * hi; ++i) {
    const double m = 0.5 * (lo + hi);
    (f(m) > 0 ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

// P from P' = P (1 - P/EA + P/GA) (the smaller root).
double FromEffective(double Peff, double EA, double GA) {
  const double q = 1 / GA - 1 / EA;
  if (std::abs(q * Peff) < 1e-14) return Peff;
  return (-1 + std::sqrt(1 + 4 * q * Peff)) / (2 * q);
}

class ColumnBucklingCase : public AnalyticCase {
 public:
  explicit ColumnBucklingCase(ColumnSpec s) : s_(std::move(s)) {}
  std::string Name() const override { return s_.name; }
  std::string Description() const override {
    return s_.hinge_at < 0
               ? "clamped column, critical load of the Reissner beam P(1 - P/EA + P/GA) = "
                 "pi^2 EI/(4L^2)"
               : "clamped column with a pivot spring at s = a: cos(lL) = (EI l/kappa) cos(la) "
                 "sin(l(L-a)), l^2 EI = P(1 - P/EA + P/GA)";
  }
  std::string ErrorMeasure() const override { return "relative critical load error"; }
  // critical: sparse LDL^T and inverse iteration (solvers/analyses/buckling.h), linear in N.
  int MaxElements() const override { return 4096; }

  Scene BuildScene(int elements) const override {
    Scene sc;
    sc.name = s_.name;
    const bool hinged = s_.hinge_at >= 0;
    const double lengths[2] = {hinged ? s_.hinge_at * s_.L : s_.L, (1 - s_.hinge_at) * s_.L};
    for (int b = 0; b < (hinged ? 2 : 1); ++b) {
      BeamSpec bs;
      bs.id = "b" + std::to_string(b + 1);
      bs.length = lengths[b];
      // Keep h uniform across the hinge: N elements per unit of length.
      bs.elements = std::max(1, int(std::lround(elements * lengths[b] / s_.L)));
      bs.section.EA = s_.EA;
      bs.section.GA1 = bs.section.GA2 = s_.GA;
      bs.section.EI1 = s_.EI;
      bs.section.EI2 = 2 * s_.EI;  // out-of-plane stiffer: the in-plane mode is the first
      bs.section.GJ = s_.EI;
      if (b == 0) bs.rotation = ReferenceFrame(Vec3::UnitX(), Vec3::UnitZ());
      sc.beams.push_back(bs);
    }
    if (hinged) {
      // About d1 = z (axis index 0): the in-plane bending axis.
      sc.joints = {JointSpec::Pivot(0, s_.kappa, PivotLaw::kLinear)};
    }
    LoadSpec f;
    f.type = LoadType::kTipForce;
    f.beam = static_cast<int>(sc.beams.size()) - 1;
    f.value_W = Vec3(-1, 0, 0);  // unit compressive pattern: lambda_cr = P_cr
    sc.loads = {f};
    return sc;
  }

  double Exact() const {
    const double L = s_.L, EI = s_.EI;
    if (s_.hinge_at < 0) return FromEffective(M_PI * M_PI * EI / (4 * L * L), s_.EA, s_.GA);
    const double a = s_.hinge_at * L;
    auto f = [&](double l) {
      return std::cos(l * L) - EI * l / s_.kappa * std::cos(l * a) * std::sin(l * (L - a));
    };
    const double l = Bisect(f, 1e-9, M_PI / (2 * L));
    return FromEffective(EI * l * l, s_.EA, s_.GA);
  }

  double Error(const Problem&, const VecX&) const override { return 0; }  // see Run

  // lambda_cr itself is extrapolated: (4 lambda_2N - lambda_N) / 3 for two levels,
  // (64 lambda_4N - 20 lambda_2N + lambda_N) / 45 for three (RichardsonCombine).
  CaseOutcome RunExtrapolated(const Solver& solver, const SolverOptions& options, int elements,
                              int levels) const override {
    RichardsonWeights(levels);  // throws on a level count it has no weights for
    CaseOutcome out;
    std::vector<double> lambdas;
    std::vector<Report> reports;
    for (int i = 0; i < levels; ++i) {
      out = Run(solver, options, elements << i);
      reports.push_back(out.report);
      lambdas.push_back(Exact() * (1 + out.signed_error));
    }
    out.report = CombineReports(reports);
    out.error = std::abs(RichardsonCombine(lambdas) - Exact()) / Exact();
    return out;
  }

  CaseOutcome Run(const Solver& solver, const SolverOptions& options, int elements) const override {
    CaseOutcome out;
    BucklingOptions bo;
    const auto wall0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    const Scene scene = SceneFor(elements);
    const BucklingResult r = FindCriticalLoad(scene, solver, options, bo);
    out.report.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    out.report.cpu_seconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    out.report.solver = solver.Name();
    out.report.iterations = r.solver_iterations;
    out.report.status = r.found ? SolverStatus::kConverged : SolverStatus::kFailed;
    out.report.message = r.message;
    out.error = r.found ? std::abs(r.lambda_cr - Exact()) / Exact() : NAN;
    out.signed_error = r.found ? (r.lambda_cr - Exact()) / Exact() : NAN;
    out.scene = scene;  // the shape: the equilibrium at lambda_cr (straight, on the path)
    out.x = r.x_cr;
    return out;
  }

 private:
  ColumnSpec s_;
};

}  // namespace

void AddBucklingCases(CaseList* cases) {
  cases->push_back(std::make_unique<ColumnBucklingCase>(ColumnSpec{"euler-column", 1e4, 1e4}));
  cases->push_back(
      std::make_unique<ColumnBucklingCase>(ColumnSpec{"euler-column-reissner", 500, 50}));
  cases->push_back(std::make_unique<ColumnBucklingCase>(
      ColumnSpec{"spring-hinged-column", 1e4, 1e4, 1.0, 1.0, 0.5, 5.0}));
}

}  // namespace jb
