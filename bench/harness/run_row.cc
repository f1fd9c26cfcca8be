// SPDX-License-Identifier: MIT
#include "bench/harness/run_row.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace jb {
namespace {

// Earlier files with 19 (no `extrapolate`), 20 (no `negative_eigenvalues`), 21 (no
// `zero_eigenvalues`) or 22 (no `extrapolate_levels`: two when `extrapolate` is 1) columns are
// read too.
constexpr int kColumns = 23, kMinColumns = 19;

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) f.push_back(item);
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}

}  // namespace

std::string RunRow::Key() const {
  return case_name + "|" + solver + "|" + std::to_string(elements) + "|" + Num(tolerance);
}

std::string RunCsvHeader() {
  return "case,solver,elements,tolerance,status,iterations,wall_seconds,error,residual,energy,"
         "cpu_seconds,wall_seconds_min,wall_seconds_max,repetitions,energy_evaluations,"
         "gradient_evaluations,jacobian_evaluations,jobs,index,extrapolate,negative_eigenvalues,"
         "zero_eigenvalues,extrapolate_levels";
}

std::string ToCsvLine(const RunRow& r) {
  std::ostringstream os;
  os << r.case_name << "," << r.solver << "," << r.elements << "," << Num(r.tolerance) << ","
     << r.status << "," << r.iterations << "," << Num(r.wall_seconds) << "," << Num(r.error) << ","
     << Num(r.residual) << "," << Num(r.energy) << "," << Num(r.cpu_seconds) << ","
     << Num(r.wall_seconds_min) << "," << Num(r.wall_seconds_max) << "," << r.repetitions << ","
     << r.energy_evaluations << "," << r.gradient_evaluations << "," << r.jacobian_evaluations
     << "," << r.jobs << "," << r.index << "," << (r.extrapolate_levels > 0 ? 1 : 0) << ","
     << r.negative_eigenvalues << "," << r.zero_eigenvalues << "," << r.extrapolate_levels;
  return os.str();
}

std::vector<RunRow> ReadRunsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ":0: cannot be read");
  std::string line;
  std::vector<RunRow> rows;
  int lineno = 0;
  std::vector<std::string> pending_error;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1) {
      if (line.rfind("case,solver,elements,tolerance", 0) != 0)
        throw std::runtime_error(path + ":1: not a jointbench runs.csv header");
      continue;
    }
    if (line.empty()) continue;
    const auto f = Split(line);
    if (static_cast<int>(f.size()) > kColumns || static_cast<int>(f.size()) < kMinColumns) {
      pending_error.push_back(path + ":" + std::to_string(lineno) + ": expected " +
                              std::to_string(kColumns) + " columns, found " +
                              std::to_string(f.size()));
      continue;
    }
    if (!pending_error.empty()) throw std::runtime_error(pending_error.front());
    try {
      RunRow r;
      r.case_name = f[0];
      r.solver = f[1];
      r.elements = std::stoi(f[2]);
      r.tolerance = std::stod(f[3]);
      r.status = f[4];
      r.iterations = std::stoi(f[5]);
      r.wall_seconds = std::stod(f[6]);
      r.error = std::stod(f[7]);
      r.residual = std::stod(f[8]);
      r.energy = std::stod(f[9]);
      r.cpu_seconds = std::stod(f[10]);
      r.wall_seconds_min = std::stod(f[11]);
      r.wall_seconds_max = std::stod(f[12]);
      r.repetitions = std::stoi(f[13]);
      r.energy_evaluations = std::stol(f[14]);
      r.gradient_evaluations = std::stol(f[15]);
      r.jacobian_evaluations = std::stol(f[16]);
      r.jobs = std::stoi(f[17]);
      r.index = std::stoi(f[18]);
      r.extrapolate_levels = f.size() > 19 && f[19] == "1" ? 2 : 0;  // files before the levels: two
      if (f.size() > 22) r.extrapolate_levels = std::stoi(f[22]);
      r.negative_eigenvalues = f.size() > 20 ? std::stoi(f[20]) : -1;
      r.zero_eigenvalues = f.size() > 21 ? std::stoi(f[21]) : -1;
      rows.push_back(r);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": bad number (" + e.what() +
                               ")");
    }
  }
  // Only a malformed LAST line is tolerated: a write cut by an interruption.
  if (pending_error.size() > 1) throw std::runtime_error(pending_error.front());
  return rows;
}

}  // namespace jb
