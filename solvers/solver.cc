// SPDX-License-Identifier: MIT
#include "solvers/solver.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>
#include <sstream>

#include "solvers/cancel.h"
#include "solvers/measure/convergence.h"
#include "solvers/saddle_escape.h"
#include "solvers/warm_up.h"

namespace jb {

std::vector<OptionSpec> Solver::AllOptionSpecs() const {
  std::vector<OptionSpec> specs = CommonOptionSpecs();
  for (OptionSpec& s : OptionSpecs()) specs.push_back(std::move(s));
  return specs;
}

bool Solver::CheckOptions(const SolverOptions& options, std::string* error) const {
  if (!options.IsValid(error)) return false;
  const std::vector<OptionSpec> own = OptionSpecs();
  for (const auto& [name, value] : options.values.all()) {
    const OptionSpec* spec = FindSpec(own, name);
    if (!spec) {
      if (error) *error = NotAnOptionMessage(name, *this);
      return false;
    }
    if (!spec->Check(value, error)) return false;
  }
  return true;
}

SolverOptions Solver::WithDefaults(const SolverOptions& options) const {
  SolverOptions resolved = options;
  for (const OptionSpec& spec : OptionSpecs())
    if (!resolved.values.Has(spec.name)) resolved.values.Set(spec.name, spec.default_value);
  return resolved;
}

void Report::AddCounts(const Report& o) {
  iterations += o.iterations;
  energy_evaluations += o.energy_evaluations;
  gradient_evaluations += o.gradient_evaluations;
  jacobian_evaluations += o.jacobian_evaluations;
  wall_seconds += o.wall_seconds;
  cpu_seconds += o.cpu_seconds;
  setup_seconds += o.setup_seconds;
}

Report CombineReports(const std::vector<Report>& reports) {
  Report total = reports.back();
  for (size_t i = 0; i + 1 < reports.size(); ++i) total.AddCounts(reports[i]);
  for (const Report& r : reports)
    if (!r.converged()) {
      total.status = r.status;
      total.message = r.message;
      break;
    }
  return total;
}

std::string ToString(SolverStatus s) {
  switch (s) {
    case SolverStatus::kConverged:
      return "converged";
    case SolverStatus::kMaxIterations:
      return "max_iterations";
    case SolverStatus::kMaxTime:
      return "max_time";
    case SolverStatus::kFailed:
      return "failed";
    case SolverStatus::kInvalidInput:
      return "invalid_input";
    case SolverStatus::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

std::string Report::BriefReport() const {
  std::ostringstream os;
  os << solver << ": " << ToString(status) << ", " << iterations << " iterations, residual "
     << residual << ", energy " << energy << ", " << wall_seconds << " s";
  return os.str();
}

std::string Report::FullReport() const {
  std::ostringstream os;
  os << "solver               " << solver << "\n"
     << "status               " << ToString(status) << (message.empty() ? "" : " (" + message + ")")
     << "\n"
     << "iterations           " << iterations << "\n"
     << "energy evaluations   " << energy_evaluations << "\n"
     << "gradient evaluations " << gradient_evaluations << "\n"
     << "jacobian evaluations " << jacobian_evaluations << "\n"
     << "wall time [s]        " << wall_seconds << "\n"
     << "cpu time [s]         " << cpu_seconds << "\n"
     << "energy J_0           " << energy << "\n"
     << "residual             " << residual << "\n"
     << "force residual       " << force_residual << "\n"
     << "stable               "
     << (negative_eigenvalues < 0 ? "unknown"
         : negative_eigenvalues == 0
             ? (zero_eigenvalues == 0
                    ? "yes"
                    : "yes, neutrally (" + std::to_string(zero_eigenvalues) + " zero eigenvalue" +
                          (zero_eigenvalues > 1 ? "s" : "") + ": a family of equilibria)")
             : "no (" + std::to_string(negative_eigenvalues) + " negative eigenvalues)")
     << "\n"
     << "quaternion drift     " << quaternion_drift << "\n"
     << "bound violation      " << bound_violation << "\n";
  return os.str();
}

nlohmann::json Report::ToJson() const {
  nlohmann::json j = {{"name", solver},
                      {"status", ToString(status)},
                      {"message", message},
                      {"iterations", iterations},
                      {"energy_evaluations", energy_evaluations},
                      {"gradient_evaluations", gradient_evaluations},
                      {"jacobian_evaluations", jacobian_evaluations},
                      {"wall_seconds", wall_seconds},
                      {"cpu_seconds", cpu_seconds},
                      {"setup_seconds", setup_seconds},
                      {"energy", energy},
                      {"residual", residual},
                      {"force_residual", force_residual},
                      {"negative_eigenvalues", negative_eigenvalues},
                      {"zero_eigenvalues", zero_eigenvalues},
                      {"quaternion_drift", quaternion_drift},
                      {"bound_violation", bound_violation}};
  if (negative_eigenvalues >= 0) j["stable"] = negative_eigenvalues == 0;
  if (!residual_trajectory.empty()) {
    j["residual_trajectory"] = residual_trajectory;
    j["energy_trajectory"] = energy_trajectory;
  }
  return j;
}

Report Solver::Solve(const Problem& problem, const SolverOptions& options, VecX* x) const {
  Report report;
  report.solver = Name();
  std::string error;
  if (!CheckOptions(options, &error)) {
    report.status = SolverStatus::kInvalidInput;
    report.message = error;
    return report;
  }
  if (x->size() != problem.num_parameters()) *x = problem.x_ref();
  SolverOptions resolved = WithDefaults(options);
  const SolverCaps caps = CapsFor(resolved);
  if (resolved.max_iterations == 0) resolved.max_iterations = caps.max_iterations;
  if (resolved.max_seconds == 0) resolved.max_seconds = caps.max_seconds;
  const double setup_seconds = WarmUpOnce(*this, problem, resolved);
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  DoSolve(problem, resolved, x, &report);
  // The common, honest part of the report: one residual for every solver, taken here unless
  // the method took it at this very state (Report::final_measure, compared bit for bit).
  std::optional<ConvergenceMeasure> measure_storage;
  auto measure = [&]() -> const ConvergenceMeasure& {
    if (!measure_storage) measure_storage.emplace(problem);
    return *measure_storage;
  };
  ConvergenceReport c;
  if (report.final_measure && report.final_measure->x.size() == x->size() &&
      report.final_measure->x == *x) {
    report.energy = report.final_measure->energy;
    c = report.final_measure->report;
  } else {
    VecX g;
    SparseMatrix H;
    report.energy = measure().tangent().Assemble(*x, &g, &H);
    c = measure().Measure(*x, g, H);
  }
  report.final_measure.reset();
  // A converged saddle: move off it along its most negative mode and solve again
  // (solvers/saddle_escape.h); kept when the new state is converged with a lower energy.
  int escapes = 0;
  for (;
       resolved.escape_saddles && escapes < 3 && report.status != SolverStatus::kInvalidInput &&
       std::isfinite(c.residual) && c.residual <= resolved.tolerance && c.negative_eigenvalues > 0;
       ++escapes) {
    VecX y;
    if (!MoveOffSaddle(problem, *x, &y)) break;
    Report again;
    again.solver = report.solver;
    DoSolve(problem, resolved, &y, &again);
    VecX g_y;
    SparseMatrix H_y;
    const double e_y = measure().tangent().Assemble(y, &g_y, &H_y);
    const ConvergenceReport c_y = measure().Measure(y, g_y, H_y);
    report.iterations += again.iterations;
    report.energy_evaluations += again.energy_evaluations;
    report.gradient_evaluations += again.gradient_evaluations;
    report.jacobian_evaluations += again.jacobian_evaluations;
    if (!(std::isfinite(c_y.residual) && c_y.residual <= resolved.tolerance && e_y < report.energy))
      break;
    *x = y;
    report.residual_trajectory.insert(report.residual_trajectory.end(),
                                      again.residual_trajectory.begin(),
                                      again.residual_trajectory.end());
    report.energy_trajectory.insert(report.energy_trajectory.end(), again.energy_trajectory.begin(),
                                    again.energy_trajectory.end());
    report.status = again.status;
    report.message = again.message;
    report.energy = e_y;
    c = c_y;
  }
  if (escapes > 0)
    report.message += "; moved off " + std::to_string(escapes) + " saddle" +
                      (escapes > 1 ? "s" : "") + " (escape_saddles)";
  if (std::isfinite(c.residual) && c.residual <= resolved.tolerance && c.negative_eigenvalues > 0)
    report.message +=
        "; the equilibrium is unstable (" + std::to_string(c.negative_eigenvalues) +
        " negative eigenvalues)" +
        (resolved.escape_saddles ? ": no move along its most negative mode reached a stable state"
                                 : "; escape_saddles is off");
  report.cpu_seconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  report.setup_seconds = setup_seconds;
  report.residual = c.residual;
  report.force_residual = c.force_residual;
  report.negative_eigenvalues = c.negative_eigenvalues;
  report.zero_eigenvalues = c.zero_eigenvalues;
  report.quaternion_drift = QuaternionDrift(problem, *x);
  report.bound_violation = BoundViolation(problem, *x);
  if (report.status != SolverStatus::kInvalidInput) {
    if (std::isfinite(report.residual) && report.residual <= options.tolerance)
      report.status = SolverStatus::kConverged;
    else if (report.status == SolverStatus::kConverged)
      report.status = SolverStatus::kFailed;
    if (CancelRequested() && !report.converged()) {
      report.status = SolverStatus::kInterrupted;
      report.message = "interrupted";
    }
  }
  return report;
}

}  // namespace jb
