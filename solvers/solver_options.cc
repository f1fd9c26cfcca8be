// SPDX-License-Identifier: MIT
#include "solvers/solver_options.h"

#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace jb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// "a", "a or b", "a, b or c".
std::string OrList(const std::vector<std::string>& words) {
  std::string s;
  for (size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return s;
}

const char* TypeOf(const OptionValue& v) {
  switch (v.index()) {
    case 0:
      return "bool";
    case 1:
      return "int";
    case 2:
      return "double";
    default:
      return "choice";
  }
}

template <class T>
const T& Typed(const OptionValues& values, const std::string& name) {
  const OptionValue* v = values.Find(name);
  if (!v) throw std::logic_error("solver option '" + name + "' has no value");
  const T* t = std::get_if<T>(v);
  if (!t)
    throw std::logic_error("solver option '" + name + "' is a " + TypeOf(*v) +
                           ", read with another type");
  return *t;
}

}  // namespace

const char* ToString(OptionType type) {
  switch (type) {
    case OptionType::kChoice:
      return "choice";
    case OptionType::kBool:
      return "bool";
    case OptionType::kInt:
      return "int";
    case OptionType::kDouble:
      return "double";
  }
  return "unknown";
}

std::string ToString(const OptionValue& value) {
  switch (value.index()) {
    case 0:
      return std::get<bool>(value) ? "true" : "false";
    case 1:
      return std::to_string(std::get<int>(value));
    case 2:
      return Number(std::get<double>(value));
    default:
      return std::get<std::string>(value);
  }
}

OptionSpec OptionSpec::Choice(std::string name, std::string default_value,
                              std::vector<std::string> choices, std::string doc) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kChoice;
  s.default_value = std::move(default_value);
  s.choices = std::move(choices);
  s.doc = std::move(doc);
  return s;
}

OptionSpec OptionSpec::Bool(std::string name, bool default_value, std::string doc) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kBool;
  s.default_value = default_value;
  s.doc = std::move(doc);
  return s;
}

OptionSpec OptionSpec::Int(std::string name, int default_value, int min, int max, std::string doc) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kInt;
  s.default_value = default_value;
  s.min = min;
  s.max = max;
  s.doc = std::move(doc);
  return s;
}

OptionSpec OptionSpec::Double(std::string name, double default_value, double min, double max,
                              std::string doc) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = OptionType::kDouble;
  s.default_value = default_value;
  s.min = min;
  s.max = max;
  s.doc = std::move(doc);
  return s;
}

OptionSpec OptionSpec::Labelled() const {
  OptionSpec s = *this;
  s.label = true;
  return s;
}

OptionSpec OptionSpec::AboveMin() const {
  OptionSpec s = *this;
  s.min_exclusive = true;
  return s;
}

OptionSpec OptionSpec::In(unsigned where) const {
  OptionSpec s = *this;
  s.scopes = where;
  return s;
}

std::string OptionSpec::Allowed() const {
  switch (type) {
    case OptionType::kChoice: {
      std::string s;
      for (const auto& c : choices) s += (s.empty() ? "" : " | ") + c;
      return s;
    }
    case OptionType::kBool:
      return "true | false";
    case OptionType::kInt:
    case OptionType::kDouble: {
      const bool has_max = type == OptionType::kInt ? max < INT_MAX : max < kInf;
      const bool has_min = type == OptionType::kInt ? min > INT_MIN : min > -kInf;
      if (has_min && has_max)
        return (min_exclusive ? "(" : "[") + Number(min) + ", " + Number(max) + "]";
      if (has_min) return (min_exclusive ? "> " : ">= ") + Number(min);
      if (has_max) return "<= " + Number(max);
      return "any";
    }
  }
  return "";
}

std::string OptionSpec::Expected() const {
  switch (type) {
    case OptionType::kChoice:
      return OrList(choices);
    case OptionType::kBool:
      return "true or false";
    case OptionType::kInt:
    case OptionType::kDouble: {
      const std::string what = type == OptionType::kInt ? "an integer" : "a number";
      const std::string range = Allowed();
      if (range == "any") return what;
      return what + (range[0] == '[' || range[0] == '(' ? " in " : " ") + range;
    }
  }
  return "";
}

std::string OptionSpec::FlagName() const {
  std::string flag = "--" + name;
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

bool OptionSpec::Check(const OptionValue& value, std::string* error) const {
  auto fail = [&]() {
    if (error) *error = name + " must be " + Expected() + ", not '" + ToString(value) + "'";
    return false;
  };
  switch (type) {
    case OptionType::kChoice: {
      const std::string* s = std::get_if<std::string>(&value);
      if (!s) return fail();
      for (const auto& c : choices)
        if (c == *s) return true;
      return fail();
    }
    case OptionType::kBool:
      return std::holds_alternative<bool>(value) ? true : fail();
    case OptionType::kInt: {
      const int* i = std::get_if<int>(&value);
      if (!i || *i < min || *i > max || (min_exclusive && *i == min)) return fail();
      return true;
    }
    case OptionType::kDouble: {
      double x = 0;
      if (const double* d = std::get_if<double>(&value))
        x = *d;
      else if (const int* i = std::get_if<int>(&value))
        x = *i;
      else
        return fail();
      if (!std::isfinite(x) || !(x >= min) || x > max || (min_exclusive && x == min)) return fail();
      return true;
    }
  }
  return fail();
}

bool OptionSpec::Parse(const std::string& text, OptionValue* value, std::string* error) const {
  OptionValue v = text;  // shown as given when it does not parse
  switch (type) {
    case OptionType::kChoice:
      break;
    case OptionType::kBool:
      if (text == "true" || text == "1")
        v = true;
      else if (text == "false" || text == "0")
        v = false;
      break;
    case OptionType::kInt: {
      int i = 0;
      const char* begin = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);
      const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), i);
      if (ec == std::errc() && end == text.data() + text.size() && begin != end) v = i;
      break;
    }
    case OptionType::kDouble: {
      double d = 0;
      const char* begin = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);
      const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), d);
      if (ec == std::errc() && end == text.data() + text.size() && begin != end) v = d;
      break;
    }
  }
  if (!Check(v, error)) return false;
  if (type == OptionType::kDouble && std::holds_alternative<int>(v))
    v = static_cast<double>(std::get<int>(v));
  *value = v;
  return true;
}

const std::vector<OptionSpec>& CommonOptionSpecs() {
  static const std::vector<OptionSpec> specs = {
      OptionSpec::Double("tolerance", 1e-10, 0, kInf,
                         "the convergence measure to reach (solvers/measure/convergence.h)")
          .AboveMin()
          .In(kSceneScope | kCommandLineScope),  // a suite has its tolerance ladder
      OptionSpec::Int("max_iterations", 0, 0, INT_MAX,
                      "iteration cap; 0: the solver's default caps"),
      OptionSpec::Double("max_seconds", 0, 0, kInf, "time cap in seconds; 0: the solver's default"),
      OptionSpec::Bool("trajectory", false, "record residual and energy after every iteration")
          .In(kCommandLineScope),
      OptionSpec::Bool("verbose", false, "print the residual at every iteration on stderr")
          .In(kCommandLineScope),
      OptionSpec::Bool("escape_saddles", true,
                       "at an unstable equilibrium, move along the most negative mode and solve "
                       "again (up to 3 times)"),
  };
  return specs;
}

const OptionSpec* FindSpec(const std::vector<OptionSpec>& specs, const std::string& name) {
  for (const OptionSpec& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}

const OptionValue* OptionValues::Find(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

const std::string& OptionValues::Choice(const std::string& name) const {
  return Typed<std::string>(*this, name);
}
bool OptionValues::Bool(const std::string& name) const { return Typed<bool>(*this, name); }
int OptionValues::Int(const std::string& name) const { return Typed<int>(*this, name); }
double OptionValues::Double(const std::string& name) const { return Typed<double>(*this, name); }

void SolverOptions::Set(const std::string& name, const OptionValue& v) {
  auto number = [&]() {
    if (const int* i = std::get_if<int>(&v)) return double(*i);
    return std::get<double>(v);
  };
  if (name == "tolerance")
    tolerance = number();
  else if (name == "max_iterations")
    max_iterations = std::get<int>(v);
  else if (name == "max_seconds")
    max_seconds = number();
  else if (name == "trajectory")
    record_trajectory = std::get<bool>(v);
  else if (name == "verbose")
    verbose = std::get<bool>(v);
  else if (name == "escape_saddles")
    escape_saddles = std::get<bool>(v);
  else
    values.Set(name, v);
}

OptionValue SolverOptions::Get(const std::string& name) const {
  if (name == "tolerance") return tolerance;
  if (name == "max_iterations") return max_iterations;
  if (name == "max_seconds") return max_seconds;
  if (name == "trajectory") return record_trajectory;
  if (name == "verbose") return verbose;
  if (name == "escape_saddles") return escape_saddles;
  if (const OptionValue* v = values.Find(name)) return *v;
  throw std::logic_error("solver option '" + name + "' has no value");
}

bool SolverOptions::Has(const std::string& name) const {
  return FindSpec(CommonOptionSpecs(), name) != nullptr || values.Has(name);
}

bool SolverOptions::IsValid(std::string* error) const {
  for (const OptionSpec& spec : CommonOptionSpecs())
    if (!spec.Check(Get(spec.name), error)) return false;
  return true;
}

}  // namespace jb
