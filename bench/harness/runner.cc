// SPDX-License-Identifier: MIT
#include "bench/harness/runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "bench/cases/analytic_case.h"
#include "bench/cases/reference/shooting.h"
#include "bench/harness/build_info.h"
#include "bench/harness/run_record.h"
#include "bench/harness/solution_json.h"
#include "bench/harness/summary.h"
#include "bench/harness/vtk_output.h"
#include "bench/verify/manufactured.h"
#include "models/scene/scene_reader.h"
#include "solvers/analyses/extrapolation.h"

namespace jb {
namespace {

std::atomic<int> g_interrupts{0};

void OnSigint(int) {
  if (++g_interrupts >= 2) std::_Exit(130);  // rows already written stay valid
}

// The shooting reference of a scene file (bench/cases/reference/shooting.h), once per file:
// every run of the scene shares it (the mesh and kinematics do not enter it).
const ShootingResult& SceneShooting(const std::string& path, const Scene& scene) {
  static std::mutex mutex;
  static std::map<std::string, ShootingResult> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it == cache.end()) {
    ShootingOptions so;
    so.continuation_steps = 10;  // extreme loads: continuation from the reference state
    it = cache.emplace(path, SolveByShooting(scene, so)).first;
  }
  return it->second;
}

// A runs.csv whose last line was cut by a kill (no final newline) loses that fragment before
// rows are appended to it: otherwise the next row would be glued onto it. Atomic: the kept
// lines go to a temporary file that replaces the original.
void DropPartialLastLine(const std::string& csv) {
  std::ifstream in(csv, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  if (text.empty() || text.back() == '\n') return;
  const size_t keep = text.rfind('\n');
  const std::string tmp = csv + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << (keep == std::string::npos ? std::string() : text.substr(0, keep + 1));
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, csv);
  std::fprintf(stderr, "%s: dropped a partial last line (an interrupted write)\n", csv.c_str());
}

// One solve of the run (a case's Run, or a scene at N elements): report and error.
CaseOutcome SolveOnce(const Suite& suite, const RunSpec& spec) {
  const SuiteSolver& ss = suite.solvers[spec.solver];
  SolverOptions o = ss.options;
  o.tolerance = spec.tolerance;
  const auto solver = MakeSolver(ss.name);
  const Kinematics kin =
      ss.kinematics == "helicoidal" ? Kinematics::kHelicoidal : Kinematics::kMidpoint;
  if (!spec.scene) {
    const auto c = MakeCase(spec.case_name);
    if (!ss.kinematics.empty()) c->set_kinematics(kin);
    return ss.extrapolate_levels
               ? c->RunExtrapolated(*solver, o, spec.elements, ss.extrapolate_levels)
               : c->Run(*solver, o, spec.elements);
  }
  if (spec.verify) {  // one mesh of `verify`: the manufactured problem of the scene at N
    Scene scene = ReadSceneFile(spec.case_name.substr(std::string(kVerifyPrefix).size()));
    if (!ss.kinematics.empty()) scene.kinematics = kin;
    VerifyOptions vo;
    vo.elements = {spec.elements};
    vo.extrapolate_levels = ss.extrapolate_levels;
    const VerifyResult r = Verify(scene, *solver, o, vo);
    CaseOutcome out;
    out.report = r.levels.at(0).report;  // with extrapolate: the finer solve's
    out.applicable = out.report.status != SolverStatus::kInvalidInput;
    out.error = r.levels[0].position_error;
    return out;
  }
  Scene scene = ReadSceneFile(spec.case_name);
  if (!ss.kinematics.empty()) scene.kinematics = kin;
  CaseOutcome out;
  if (ss.extrapolate_levels) {  // every level's solve, total time
    const ExtrapolationResult r = SolveExtrapolated(scene, {spec.elements, 1.0, {}}, *solver, o,
                                                    nullptr, ss.extrapolate_levels);
    out.report = r.Total();
    out.applicable = out.report.status != SolverStatus::kInvalidInput;
    out.error = std::numeric_limits<double>::quiet_NaN();  // no exact solution, unless:
    if (suite.scene_reference == "shooting" && out.applicable && !r.beams.empty()) {
      // The extrapolated tip, the quantity an extrapolated run is for, against the reference.
      const ShootingResult& ref = SceneShooting(spec.case_name, scene);
      if (ref.converged)
        out.error = (r.beams.back().tip_position - ref.beams.back().tip_position_W).norm() /
                    scene.TotalLength();
    }
    out.scene = r.finest_scene;
    out.x = r.x_fine();
    return out;
  }
  Problem problem(scene, {spec.elements, 1.0, {}});
  VecX x = problem.x_ref();
  out.report = solver->Solve(problem, o, &x);
  out.applicable = out.report.status != SolverStatus::kInvalidInput;
  out.error = std::numeric_limits<double>::quiet_NaN();  // no exact solution, unless:
  if (suite.scene_reference == "shooting" && out.applicable) {
    const ShootingResult& ref = SceneShooting(spec.case_name, scene);
    if (ref.converged)
      out.error = (TipPosition(problem, x, static_cast<int>(scene.beams.size()) - 1) -
                   ref.beams.back().tip_position_W)
                      .norm() /
                  scene.TotalLength();
  }
  out.scene = scene;
  out.elements_override = spec.elements;
  out.x = std::move(x);
  return out;
}

std::string StatusOf(const CaseOutcome& out) {
  return out.applicable ? ToString(out.report.status) : "not_applicable";
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string VtkFileName(const RunSpec& spec, const std::string& solver_label) {
  char tol[32];
  std::snprintf(tol, sizeof tol, "%g", spec.tolerance);
  const std::string name = std::filesystem::path(spec.case_name).stem().string();
  return std::to_string(spec.index) + "-" + name + "-" + solver_label + "-N" +
         std::to_string(spec.elements) + "-tol" + tol + ".vtp";
}

RunRow ExecuteRun(const Suite& suite, const RunSpec& spec, int jobs, const std::string& vtk_path) {
  RunRow row;
  row.case_name = spec.case_name;
  row.solver = suite.solvers[spec.solver].label;
  row.elements = spec.elements;
  row.tolerance = spec.tolerance;
  row.index = spec.index;
  row.jobs = jobs;
  row.extrapolate_levels = suite.solvers[spec.solver].extrapolate_levels;
  const int reps = suite.repetitions;
  if (reps > 1 && suite.warmup) SolveOnce(suite, spec);
  std::vector<double> walls;
  for (int r = 0; r < reps; ++r) {
    CaseOutcome out;
    try {
      out = SolveOnce(suite, spec);
    } catch (const std::exception& e) {  // bad scene file in a suite, etc.: recorded, not fatal
      std::fprintf(stderr, "run %d (%s): %s\n", spec.index, spec.case_name.c_str(), e.what());
      row.status = "error";
      walls.push_back(0);
      break;
    }
    walls.push_back(out.report.wall_seconds);
    if (r > 0) continue;
    row.status = StatusOf(out);
    row.iterations = out.report.iterations;
    row.error = out.error;
    row.residual = out.report.residual;
    row.energy = out.report.energy;
    row.cpu_seconds = out.report.cpu_seconds;
    row.energy_evaluations = out.report.energy_evaluations;
    row.gradient_evaluations = out.report.gradient_evaluations;
    row.jacobian_evaluations = out.report.jacobian_evaluations;
    row.negative_eigenvalues = out.report.negative_eigenvalues;
    row.zero_eigenvalues = out.report.zero_eigenvalues;
    if (!out.applicable) break;  // nothing to time
    if (!vtk_path.empty() && out.x.size()) {
      const Problem p(out.scene, {out.elements_override, 1.0, {}});
      if (out.x.size() == p.num_parameters()) WriteShapeVtp(vtk_path, p, out.x);
    }
  }
  row.repetitions = static_cast<int>(walls.size());
  row.wall_seconds = Median(walls);
  row.wall_seconds_min = *std::min_element(walls.begin(), walls.end());
  row.wall_seconds_max = *std::max_element(walls.begin(), walls.end());
  return row;
}

namespace {

// Progress on standard error: a refreshed line on a terminal, else a line per finished case.
class Progress {
 public:
  Progress(const std::vector<RunSpec>& todo) : total_(todo.size()) {
    for (const auto& r : todo) ++remaining_[r.case_name];
    tty_ = isatty(fileno(stderr));
    start_ = std::chrono::steady_clock::now();
  }
  void Done(const RunRow& row) {
    ++done_;
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = el / done_ * (total_ - done_);
    case_seconds_[row.case_name] += row.wall_seconds;
    if (tty_) {
      std::fprintf(stderr, "\r\033[K[%zu/%zu] %s %s N=%d tol=%g: %s  elapsed %.0fs  ETA %.0fs",
                   done_, total_, row.case_name.c_str(), row.solver.c_str(), row.elements,
                   row.tolerance, row.status.c_str(), el, eta);
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else if (--remaining_[row.case_name] == 0) {
      std::fprintf(stderr, "[%zu/%zu] %s done (solver time %.2f s), elapsed %.0f s, ETA %.0f s\n",
                   done_, total_, row.case_name.c_str(), case_seconds_[row.case_name], el, eta);
    }
  }

 private:
  size_t total_, done_ = 0;
  bool tty_;
  std::map<std::string, int> remaining_;
  std::map<std::string, double> case_seconds_;
  std::chrono::steady_clock::time_point start_;
};

void WriteRecord(const Suite& suite, const RunnerOptions& o, const std::string& start,
                 const std::string& end, const RunnerResult& r) {
  nlohmann::json j = BuildEnvironmentRecord();
  j["provenance"] = Provenance();
  j["start_time"] = start;
  j["end_time"] = end.empty() ? nlohmann::json(nullptr) : nlohmann::json(end);
  j["command_line"] = o.command_line;
  j["jobs"] = o.jobs;
  j["shard"] = {{"index", o.shard_index}, {"count", o.shard_count}};
  j["resumed"] = o.resume;
  j["runs"] = {{"executed", r.executed}, {"skipped", r.skipped}, {"interrupted", r.interrupted}};
  j["suite"] = suite.ToJson();
  WriteJsonFile(o.out_dir + "/run.json", j);
}

}  // namespace

RunnerResult RunSuite(const Suite& suite, const RunnerOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(o.out_dir);
  const std::string csv = o.out_dir + "/runs.csv";
  std::set<std::string> done;
  RunnerResult result;
  if (o.resume && fs::exists(csv))
    for (const RunRow& r : ReadRunsCsv(csv)) done.insert(r.Key());
  std::vector<RunSpec> todo;
  for (const RunSpec& r : ExpandSuite(suite)) {
    if (r.index % o.shard_count != o.shard_index) continue;
    RunRow key;
    key.case_name = r.case_name;
    key.solver = suite.solvers[r.solver].label;
    key.elements = r.elements;
    key.tolerance = r.tolerance;
    if (done.count(key.Key())) {
      ++result.skipped;
      continue;
    }
    todo.push_back(r);
  }
  const bool append = o.resume && fs::exists(csv);
  if (append) DropPartialLastLine(csv);
  std::ofstream out(csv, append ? std::ios::app : std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + csv);
  if (!append) out << RunCsvHeader() << "\n" << std::flush;
  if (o.vtk) fs::create_directories(o.out_dir + "/vtk");
  const std::string start = NowIso8601();
  WriteRecord(suite, o, start, "", result);
  g_interrupts = 0;
  auto old_handler = std::signal(SIGINT, OnSigint);
  auto old_term_handler = std::signal(SIGTERM, OnSigint);  // a batch system's stop: the same
  Progress progress(todo);
  std::mutex mu;
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; g_interrupts == 0 && (i = next++) < todo.size();) {
      const RunRow row = ExecuteRun(
          suite, todo[i], o.jobs,
          o.vtk ? o.out_dir + "/vtk/" + VtkFileName(todo[i], suite.solvers[todo[i].solver].label)
                : std::string());
      std::lock_guard<std::mutex> lock(mu);
      out << ToCsvLine(row) << "\n" << std::flush;
      ++result.executed;
      progress.Done(row);
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < std::max(1, o.jobs); ++k) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::signal(SIGINT, old_handler);
  std::signal(SIGTERM, old_term_handler);
  out.close();
  result.interrupted = g_interrupts > 0;
  result.rows = ReadRunsCsv(csv);
  std::sort(result.rows.begin(), result.rows.end(),
            [](const RunRow& a, const RunRow& b) { return a.index < b.index; });
  WriteRecord(suite, o, start, NowIso8601(), result);
  WriteSummaryFiles(o.out_dir, result.rows);
  return result;
}

}  // namespace jb
