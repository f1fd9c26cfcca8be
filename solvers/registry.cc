// SPDX-License-Identifier: MIT
// The solver registry: the built-in solvers, one line each, and those registered later
// (RegisterSolver); the option catalogue the front ends are made from.
#include <algorithm>
#include <cctype>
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

bool SnakeCase(const std::string& s) {
  if (s.empty() || !std::islower(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::islower(static_cast<unsigned char>(c)) ||
           std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool SameMeaning(const OptionSpec& a, const OptionSpec& b) {
  return a.type == b.type && a.choices == b.choices && a.min == b.min && a.max == b.max &&
         a.min_exclusive == b.min_exclusive;
}

// The checks of RegisterSolver (solver.h), against the solvers registered so far.
void CheckSpecs(const std::vector<Entry>& entries, const std::string& name, const Solver& solver) {
  auto fail = [&](const std::string& what) {
    throw std::logic_error("RegisterSolver(\"" + name + "\"): " + what);
  };
  const std::vector<OptionSpec> own = solver.OptionSpecs();
  for (size_t i = 0; i < own.size(); ++i) {
    const OptionSpec& s = own[i];
    if (!SnakeCase(s.name)) fail("option '" + s.name + "' is not a snake_case name");
    if (s.name == "name" || FindSpec(CommonOptionSpecs(), s.name))
      fail("option '" + s.name + "' is a common option or the solver's name");
    for (size_t j = 0; j < i; ++j)
      if (own[j].name == s.name) fail("option '" + s.name + "' is declared twice");
    std::string error;
    if (!s.Check(s.default_value, &error)) fail("the default of option " + error);
    if (s.type == OptionType::kChoice && s.choices.empty())
      fail("option '" + s.name + "' has no choices");
    if (s.doc.empty()) fail("option '" + s.name + "' has no doc line");
    for (const Entry& e : entries) {
      const std::vector<OptionSpec> theirs = e.factory()->OptionSpecs();
      const OptionSpec* other = FindSpec(theirs, s.name);
      if (other && !SameMeaning(*other, s))
        fail("option '" + s.name + "' differs in type, values or range from " + e.name + "'s");
    }
  }
}

void Add(Registry& r, const std::string& name, SolverFactory factory) {
  for (const Entry& e : r.entries)
    if (e.name == name) throw std::logic_error("RegisterSolver: '" + name + "' is registered");
  const std::unique_ptr<Solver> solver = factory();
  if (!solver || solver->Name() != name)
    throw std::logic_error("RegisterSolver(\"" + name + "\"): the factory makes " +
                           (solver ? "'" + solver->Name() + "'" : std::string("nothing")));
  CheckSpecs(r.entries, name, *solver);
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

std::vector<DeclaredOption> DeclaredOptions(unsigned scope) {
  std::vector<DeclaredOption> out;
  for (const OptionSpec& s : CommonOptionSpecs())
    if (s.scopes & scope) out.push_back({s, {}});
  for (const Entry& e : Entries())
    for (const OptionSpec& s : e.factory()->OptionSpecs()) {
      auto it = std::find_if(out.begin(), out.end(),
                             [&](const DeclaredOption& d) { return d.spec.name == s.name; });
      if (it == out.end())
        out.push_back({s, {e.name}});
      else
        it->solvers.push_back(e.name);
    }
  return out;
}

std::string NotAnOptionMessage(const std::string& option, const Solver& solver) {
  std::string own;
  for (const OptionSpec& s : solver.AllOptionSpecs()) own += (own.empty() ? "" : ", ") + s.name;
  std::string message =
      option + " is not an option of " + solver.Name() + " (its options: " + own + ")";
  for (const DeclaredOption& d : DeclaredOptions())
    if (d.spec.name == option && !d.solvers.empty()) {
      std::string others;
      for (const auto& n : d.solvers) others += (others.empty() ? "" : ", ") + n;
      message += "; " + option + " is an option of " + others;
    }
  return message;
}

}  // namespace jb
