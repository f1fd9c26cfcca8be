// SPDX-License-Identifier: MIT
// Solver options, declared once. Like Ceres' Solver::Options (inline defaults, IsValid), but
// data-driven: every option is an OptionSpec (name, type, default, allowed values or range, a
// one-line doc), and the front ends (the scene's `solver:` block, suite entries, the command
// line's flags, Python's keyword arguments, `jointbench solvers`) are generated from the specs.
//
//   - The options every solver takes (tolerance, max_iterations, max_seconds, trajectory,
//     verbose) are CommonOptionSpecs() below; their values are the typed fields of
//     SolverOptions, which solvers read directly (options.tolerance).
//   - A solver declares its own options in its file (Solver::OptionSpecs(), one line each,
//     e.g. OptionSpec::Choice("trust_region", "lm", {"lm", "dogleg"}, "...")); their values
//     are SolverOptions::values, read with the typed getters (options.Choice("trust_region")).
//     Solver::Solve fills in the defaults of the solver's specs before the solve and rejects
//     values the solver does not declare.
//
// Naming: an option's `name` is snake_case; it is the scene and suite key and the Python
// keyword; the command-line flag is `--` + name with '_' -> '-' (FlagName).
#pragma once

#include <limits>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace jb {

enum class OptionType { kChoice, kBool, kInt, kDouble };
const char* ToString(OptionType type);  // "choice", "bool", "int", "double"

// A value: bool, int, double or (kChoice) std::string.
using OptionValue = std::variant<bool, int, double, std::string>;
std::string ToString(const OptionValue& value);  // "lm", "true", "5000", "1e-10"

// Where an option can be given (common options only; a solver's own are everywhere).
enum OptionScope : unsigned {
  kSceneScope = 1,        // a scene's `solver:` block
  kSuiteScope = 2,        // a suite file's solver entry
  kCommandLineScope = 4,  // the flags of solve, critical, path; Python's keyword arguments
  kEveryScope = 7,
};

struct OptionSpec {
  std::string name;  // snake_case
  OptionType type = OptionType::kBool;
  OptionValue default_value = false;
  std::vector<std::string> choices;  // kChoice: the allowed values
  // kInt, kDouble: the allowed range [min, max] ((min, max] with min_exclusive); doubles are
  // always finite.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::string doc;  // one line
  // A suite entry's default label gets "-VALUE" when this option is not at its default
  // ("ceres-energy-dogleg").
  bool label = false;
  unsigned scopes = kEveryScope;

  static OptionSpec Choice(std::string name, std::string default_value,
                           std::vector<std::string> choices, std::string doc);
  static OptionSpec Bool(std::string name, bool default_value, std::string doc);
  static OptionSpec Int(std::string name, int default_value, int min, int max, std::string doc);
  static OptionSpec Double(std::string name, double default_value, double min, double max,
                           std::string doc);
  OptionSpec Labelled() const;           // label = true
  OptionSpec AboveMin() const;           // min_exclusive = true
  OptionSpec In(unsigned scopes) const;  // scopes

  // "lm or dogleg", "true or false", "an integer >= 0", "a number > 0", "a number in [0, 1]".
  std::string Expected() const;
  // "lm | dogleg", "true | false", ">= 0", "> 0", "[0, 1]": for tables.
  std::string Allowed() const;
  std::string FlagName() const;  // "--trust-region"
  // Whether `value` has this option's type and is allowed; else *error = "NAME must be
  // EXPECTED, not 'VALUE'".
  bool Check(const OptionValue& value, std::string* error) const;
  // The value of a text (a flag's argument): parsed for the type, then checked.
  bool Parse(const std::string& text, OptionValue* value, std::string* error) const;
};
// The options of every solver, in this order: tolerance, max_iterations, max_seconds,
// trajectory, verbose.
const std::vector<OptionSpec>& CommonOptionSpecs();
const OptionSpec* FindSpec(const std::vector<OptionSpec>& specs, const std::string& name);

// Option values by name.
class OptionValues {
 public:
  void Set(const std::string& name, OptionValue value) { values_[name] = std::move(value); }
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  const OptionValue* Find(const std::string& name) const;
  void Erase(const std::string& name) { values_.erase(name); }
  bool empty() const { return values_.empty(); }
  const std::map<std::string, OptionValue>& all() const { return values_; }
  // Typed getters: throw std::logic_error when the value is missing or of another type (a
  // programming error: Solver::Solve sets every option its solver declares).
  const std::string& Choice(const std::string& name) const;
  bool Bool(const std::string& name) const;
  int Int(const std::string& name) const;
  double Double(const std::string& name) const;

 private:
  std::map<std::string, OptionValue> values_;
};

struct SolverOptions {
  // The common options (CommonOptionSpecs()).
  double tolerance = 1e-10;        // on the convergence measure (solvers/measure/convergence.h)
  int max_iterations = 0;          // 0: the solver's default (Solver::Caps)
  double max_seconds = 0;          // 0: the solver's default
  bool record_trajectory = false;  // `trajectory`: residual and energy after every iteration
  bool verbose = false;            // the residual at every iteration on standard error
  bool escape_saddles = true;      // leave an unstable equilibrium (solvers/saddle_escape.h)
  // The solver's own options (Solver::OptionSpecs()), by name.
  OptionValues values;

  // By name: a common option is its field, any other an entry of `values`.
  void Set(const std::string& name, const OptionValue& value);
  OptionValue Get(const std::string& name) const;  // throws std::logic_error if unset
  bool Has(const std::string& name) const;         // common, or set in `values`

  const std::string& Choice(const std::string& name) const { return values.Choice(name); }
  bool Bool(const std::string& name) const { return values.Bool(name); }
  int Int(const std::string& name) const { return values.Int(name); }
  double Double(const std::string& name) const { return values.Double(name); }

  // The common options within their ranges. Solver::CheckOptions also checks `values` against
  // the solver's specs.
  bool IsValid(std::string* error) const;
};

}  // namespace jb
