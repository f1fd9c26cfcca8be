// SPDX-License-Identifier: MIT
// The solver registry: the built-in solvers, one line each, and those registered later
// (RegisterSolver).
#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "solvers/methods/ceres_energy.h"
#include "solvers/methods/ceres_equilibrium.h"
#include "solvers/methods/gradient_flow.h"
#include "solvers/methods/newton_rtr.h"

namespace jb {
namespace {

struct Entry {
  std::string name;
  SolverFactory factory;
};

struct Registry {
  std::mutex mutex;
  std::vector<Entry> entries;
};

void Add(Registry& r, const std::string& name, SolverFactory factory);

void RegisterBuiltins(Registry& r) {
  Add(r, "ceres-energy", [] { return std::make_unique<CeresEnergySolver>(); });
  Add(r, "ceres-equilibrium", [] { return std::make_unique<CeresEquilibriumSolver>(); });
  Add(r, "gradient-flow-l2", [] { return std::make_unique<GradientFlowSolver>(FlowMetric::kL2); });
  Add(r, "gradient-flow-h1", [] { return std::make_unique<GradientFlowSolver>(FlowMetric::kH1); });
  Add(r, "newton-rtr", [] { return std::make_unique<NewtonRtrSolver>(); });
}

Registry& TheRegistry() {
  static Registry* r = [] {
    auto* registry = new Registry;  // never destroyed: solvers may be made during exit
    RegisterBuiltins(*registry);
    return registry;
  }();
  return *r;
}

void Add(Registry& r, const std::string& name, SolverFactory factory) {
  for (const Entry& e : r.entries)
    if (e.name == name) throw std::logic_error("RegisterSolver: '" + name + "' is registered");
  const std::unique_ptr<Solver> solver = factory();
  if (!solver || solver->Name() != name)
    throw std::logic_error("RegisterSolver(\"" + name + "\"): the factory makes " +
                           (solver ? "'" + solver->Name() + "'" : std::string("nothing")));
  r.entries.push_back({name, std::move(factory)});
}

std::vector<Entry> Entries() {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  return r.entries;
}

}  // namespace

void RegisterSolver(const std::string& name, SolverFactory factory) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  Add(r, name, std::move(factory));
}

bool UnregisterSolver(const std::string& name) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = std::find_if(r.entries.begin(), r.entries.end(),
                               [&](const Entry& e) { return e.name == name; });
  if (it == r.entries.end()) return false;
  r.entries.erase(it);
  return true;
}

std::vector<std::string> SolverNames() {
  std::vector<std::string> names;
  for (const Entry& e : Entries()) names.push_back(e.name);
  return names;
}

std::unique_ptr<Solver> MakeSolver(const std::string& name) {
  for (const Entry& e : Entries())
    if (e.name == name) return e.factory();
  return nullptr;
}

}  // namespace jb
