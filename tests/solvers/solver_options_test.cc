// SPDX-License-Identifier: MIT
// Solver options declared once (solvers/solver_options.h) and the runtime registry
// (solvers/registry.cc): the specs' checks and messages, the built-in declarations, the
// registry's order and consistency checks, and the proof that a new option is one line of its
// solver: a solver registered from this test binary, with an option of its own, is known to the
// scene reader, the suite reader, the command-line flags, `jointbench solvers` and the
// validation, without a change anywhere else.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/harness/suite.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "solvers/methods/newton_rtr.h"
#include "solvers/solver.h"

namespace jb {
namespace {

TEST(OptionSpec, ChecksTypeAndValuesWithTheCommandLineMessages) {
  const OptionSpec c = OptionSpec::Choice("integrator", "implicit", {"implicit", "explicit"}, "d");
  std::string error;
  EXPECT_TRUE(c.Check(std::string("explicit"), &error));
  EXPECT_FALSE(c.Check(std::string("rk4"), &error));
  EXPECT_EQ(error, "integrator must be implicit or explicit, not 'rk4'");
  EXPECT_FALSE(c.Check(3, &error));
  const OptionSpec t = OptionSpec::Choice("x", "a", {"a", "b", "c"}, "d");
  EXPECT_EQ(t.Expected(), "a, b or c");
  EXPECT_EQ(t.Allowed(), "a | b | c");

  const OptionSpec i = OptionSpec::Int("max_iterations", 0, 0, INT_MAX, "d");
  EXPECT_TRUE(i.Check(0, &error));
  EXPECT_FALSE(i.Check(-1, &error));
  EXPECT_EQ(error, "max_iterations must be an integer >= 0, not '-1'");
  OptionValue v;
  EXPECT_TRUE(i.Parse("12", &v, &error));
  EXPECT_EQ(std::get<int>(v), 12);
  EXPECT_FALSE(i.Parse("1.5", &v, &error));
  EXPECT_EQ(error, "max_iterations must be an integer >= 0, not '1.5'");

  const OptionSpec d = OptionSpec::Double("tolerance", 1e-10, 0, 1e300, "d").AboveMin();
  EXPECT_EQ(d.Expected(), "a number in (0, 1e+300]");
  const OptionSpec p = OptionSpec::Double("tolerance", 1e-10, 0, INFINITY, "d").AboveMin();
  EXPECT_EQ(p.Expected(), "a number > 0");
  EXPECT_FALSE(p.Check(0.0, &error));
  EXPECT_FALSE(p.Check(std::nan(""), &error));
  EXPECT_FALSE(p.Check(INFINITY, &error));
  EXPECT_TRUE(p.Check(1, &error));  // an integer is a number
  EXPECT_TRUE(p.Parse("1e-9", &v, &error));
  EXPECT_EQ(std::get<double>(v), 1e-9);
  EXPECT_FALSE(p.Parse("tight", &v, &error));
  EXPECT_EQ(error, "tolerance must be a number > 0, not 'tight'");

  const OptionSpec b = OptionSpec::Bool("verbose", false, "d");
  EXPECT_TRUE(b.Parse("true", &v, &error));
  EXPECT_TRUE(std::get<bool>(v));
  EXPECT_FALSE(b.Parse("maybe", &v, &error));
  EXPECT_EQ(error, "verbose must be true or false, not 'maybe'");
  EXPECT_EQ(OptionSpec::Choice("trust_region", "lm", {"lm"}, "d").FlagName(), "--trust-region");
}

TEST(SolverOptions, CommonOptionsAreFieldsAndTheRestAreValues) {
  SolverOptions o;
  o.Set("tolerance", 1e-6);
  o.Set("max_iterations", 7);
  o.Set("trajectory", true);
  o.Set("trust_region", std::string("dogleg"));
  EXPECT_EQ(o.tolerance, 1e-6);
  EXPECT_EQ(o.max_iterations, 7);
  EXPECT_TRUE(o.record_trajectory);
  EXPECT_EQ(o.Choice("trust_region"), "dogleg");
  EXPECT_EQ(std::get<double>(o.Get("tolerance")), 1e-6);
  EXPECT_THROW(o.Choice("integrator"), std::logic_error);  // not set: Solve sets the defaults
  EXPECT_THROW(o.Int("trust_region"), std::logic_error);   // another type
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.tolerance = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "tolerance must be a number > 0, not '0'");
}

// The built-in declarations: the options of today's front ends, with today's defaults.
TEST(SolverRegistry, BuiltInSolversAndTheirOptions) {
  EXPECT_EQ(SolverNames(),
            (std::vector<std::string>{"ceres-energy", "ceres-equilibrium", "gradient-flow-l2",
                                      "gradient-flow-h1", "newton-rtr"}));
  auto names = [](const std::string& solver) {
    std::vector<std::string> n;
    for (const OptionSpec& s : MakeSolver(solver)->OptionSpecs()) n.push_back(s.name);
    return n;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(names("ceres-energy"), (V{"trust_region", "linear_solver"}));
  EXPECT_EQ(names("ceres-equilibrium"), (V{"trust_region", "linear_solver"}));
  EXPECT_EQ(names("gradient-flow-l2"), (V{"integrator"}));
  EXPECT_EQ(names("gradient-flow-h1"), (V{"integrator", "metric"}));
  EXPECT_EQ(names("newton-rtr"), V{});
  std::vector<std::string> flags;
  for (const DeclaredOption& d : DeclaredOptions(kCommandLineScope)) flags.push_back(d.spec.name);
  EXPECT_EQ(flags, (V{"tolerance", "max_iterations", "max_seconds", "trajectory", "verbose",
                      "escape_saddles", "trust_region", "linear_solver", "integrator", "metric"}));
  const SolverOptions d = MakeSolver("gradient-flow-h1")->WithDefaults({});
  EXPECT_EQ(d.Choice("integrator"), "implicit");
  EXPECT_EQ(d.Choice("metric"), "report");
  EXPECT_EQ(MakeSolver("ceres-energy")->WithDefaults({}).Choice("trust_region"), "lm");
  EXPECT_EQ(MakeSolver("ceres-energy")->WithDefaults({}).Choice("linear_solver"), "auto");
}

TEST(SolverRegistry, SolveRejectsAnOptionItsSolverDoesNotDeclare) {
  SolverOptions o;
  o.values.Set("metric", std::string("stiffness"));
  std::string error;
  EXPECT_FALSE(MakeSolver("gradient-flow-l2")->CheckOptions(o, &error));
  EXPECT_EQ(error,
            "metric is not an option of gradient-flow-l2 (its options: tolerance, max_iterations, "
            "max_seconds, trajectory, verbose, escape_saddles, integrator); metric is an option of "
            "gradient-flow-h1");
  EXPECT_TRUE(MakeSolver("gradient-flow-h1")->CheckOptions(o, &error));
  o.values.Set("metric", std::string("h2"));
  EXPECT_FALSE(MakeSolver("gradient-flow-h1")->CheckOptions(o, &error));
  EXPECT_EQ(error, "metric must be report or stiffness, not 'h2'");
}

// ---------------------------------------------------------------------------------------------
// A solver of this test binary only: newton-rtr's solve, and one option of its own.

class EchoSolver : public Solver {
 public:
  std::string Name() const override { return "test-echo"; }
  std::string Description() const override { return "newton-rtr, echoing its option"; }
  std::vector<OptionSpec> OptionSpecs() const override {
    return {OptionSpec::Double("echo_gain", 0.5, 0, 1, "test only: echoed in the message")};
  }

 private:
  void DoSolve(const Problem& problem, const SolverOptions& options, VecX* x,
               Report* report) const override {
    SolverOptions common = options;
    common.values = {};
    *report = NewtonRtrSolver().Solve(problem, common, x);
    report->message = "echo_gain " + ToString(options.Double("echo_gain"));
  }
};

// Registered for the scope of a test (the other tests iterate over the built-in solvers).
class ScopedSolver {
 public:
  ScopedSolver(const std::string& name, SolverFactory factory) : name_(name) {
    RegisterSolver(name, std::move(factory));
  }
  ~ScopedSolver() { UnregisterSolver(name_); }

 private:
  std::string name_;
};

std::string SceneWithSolver(const std::string& solver_block) {
  return "name: one\n"
         "beams:\n"
         "  - {id: b1, length: 1, elements: 2, section: {EA: 1.0e3, GA: 1.0e3, EI: 1, GJ: 1}}\n"
         "loads:\n"
         "  - {type: tip_force, beam: b1, value: [0, -0.1, 0]}\n"
         "solver: " +
         solver_block + "\n";  // line 6
}

void ExpectError(const std::function<void()>& f, int line, const std::string& key,
                 const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SolverRegistry, ANewOptionIsOneLineOfItsSolver) {
  const ScopedSolver echo("test-echo", [] { return std::make_unique<EchoSolver>(); });
  EXPECT_EQ(SolverNames().back(), "test-echo");

  // The scene reader: the key, its value checked against the spec, the nearest-key suggestion.
  const Scene scene = ReadSceneString(SceneWithSolver("{name: test-echo, echo_gain: 0.25}"), "t");
  EXPECT_EQ(scene.solver->options.Double("echo_gain"), 0.25);
  ExpectError([] { ReadSceneString(SceneWithSolver("{name: test-echo, echo_gain: 2}"), "t"); }, 6,
              "solver.echo_gain", "got 2, expected a number in [0, 1]");
  ExpectError([] { ReadSceneString(SceneWithSolver("{name: test-echo, echo_gian: 1}"), "t"); }, 6,
              "solver.echo_gian", "unknown key (did you mean 'echo_gain'?)");

  // Chosen, it reaches the solver; given to another solver, it is an error naming both.
  const SolverChoice c = ChooseSolver(scene, SolverFlags{});
  EXPECT_EQ(c.name, "test-echo");
  Problem problem(scene);
  VecX x = problem.x_ref();
  const Report r = MakeSolver(c.name)->Solve(problem, c.options, &x);
  EXPECT_TRUE(r.converged()) << r.FullReport();
  EXPECT_EQ(r.message, "echo_gain 0.25");
  VecX y = problem.x_ref();
  EXPECT_EQ(MakeSolver(c.name)->Solve(problem, SolverOptions{}, &y).message, "echo_gain 0.5");
  SolverFlags other;
  other.solver = "newton-rtr";
  ExpectError(
      [&] { ChooseSolver(scene, other); }, 6, "solver.echo_gain",
      "echo_gain is not an option of newton-rtr (its options: tolerance, max_iterations, "
      "max_seconds, trajectory, verbose, escape_saddles); echo_gain is an option of test-echo");

  // The command line: --echo-gain, parsed and checked by ChooseSolver.
  CLI::App app;
  SolverFlags flags;
  flags.Add(&app);
  const char* argv[] = {"jointbench", "--echo-gain", "0.75"};
  app.parse(3, const_cast<char**>(argv));
  EXPECT_EQ(flags.given.at("echo_gain"), "0.75");
  EXPECT_EQ(ChooseSolver(scene, flags).options.Double("echo_gain"), 0.75);
  flags.given["echo_gain"] = "-1";
  ExpectError([&] { ChooseSolver(scene, flags); }, 0, "--echo-gain",
              "echo_gain must be a number in [0, 1], not '-1'");

  // The suite reader: per entry, against the entry's solver; and the suite's JSON.
  const Suite suite = ReadSuiteString(
      "name: s\ncases: [euler-column]\nsolvers: [{name: test-echo, echo_gain: 1}]\n"
      "meshes: [8]\ntolerances: [1.0e-6]\n",
      "s.yaml");
  EXPECT_EQ(suite.solvers[0].options.Double("echo_gain"), 1.0);
  EXPECT_EQ(suite.ToJson()["solvers"][0]["echo_gain"], 1.0);
  ExpectError(
      [] {
        ReadSuiteString(
            "name: s\ncases: [euler-column]\nsolvers: [{name: newton-rtr, echo_gain: 1}]\n"
            "meshes: [8]\ntolerances: [1.0e-6]\n",
            "s.yaml");
      },
      3, "solvers[0].echo_gain", "echo_gain is not an option of newton-rtr");

  // `jointbench solvers` and its Markdown table.
  const std::string listing = SolversListing();
  EXPECT_NE(listing.find("test-echo\n    newton-rtr, echoing its option\n"), std::string::npos);
  EXPECT_NE(listing.find("    echo_gain: double [0, 1], default 0.5\n"
                         "        test only: echoed in the message\n"),
            std::string::npos)
      << listing;
  EXPECT_NE(SolversListing(true).find("| `echo_gain` | `--echo-gain` | double | [0, 1] | `0.5` |"),
            std::string::npos)
      << SolversListing(true);
}

// The listing's unindented lines are the solver names and "word:" lines (paper/scene_figures.py
// reads the names so).
TEST(SolverRegistry, ListingNamesTheSolversOnUnindentedLines) {
  std::istringstream in(SolversListing());
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == ' ') continue;
    const std::string word = line.substr(0, line.find(' '));
    if (word.find(':') == std::string::npos) names.push_back(word);
  }
  EXPECT_EQ(names, SolverNames());
}

// docs/solvers.md holds the table `jointbench solvers --markdown` prints (regenerate it there).
TEST(SolverRegistry, DocsHoldTheGeneratedOptionsTable) {
  std::ifstream in(std::string(JB_SOURCE_DIR) + "/docs/solvers.md");
  std::stringstream docs;
  docs << in.rdbuf();
  EXPECT_NE(docs.str().find(SolversListing(true)), std::string::npos) << SolversListing(true);
}

TEST(SolverRegistry, RejectsInconsistentRegistrations) {
  EXPECT_THROW(RegisterSolver("newton-rtr", [] { return std::make_unique<NewtonRtrSolver>(); }),
               std::logic_error);  // taken
  EXPECT_THROW(RegisterSolver("other", [] { return std::make_unique<NewtonRtrSolver>(); }),
               std::logic_error);  // the factory makes newton-rtr
  class Declaring : public EchoSolver {
   public:
    explicit Declaring(OptionSpec spec) : spec_(std::move(spec)) {}
    std::string Name() const override { return "test-declaring"; }
    std::vector<OptionSpec> OptionSpecs() const override { return {spec_}; }

   private:
    OptionSpec spec_;
  };
  auto rejected = [&](const OptionSpec& spec) {
    try {
      RegisterSolver("test-declaring", [spec] { return std::make_unique<Declaring>(spec); });
    } catch (const std::logic_error& e) {
      return std::string(e.what());
    }
    UnregisterSolver("test-declaring");
    return std::string();
  };
  // trust_region means lm | dogleg on every front end.
  EXPECT_NE(rejected(OptionSpec::Bool("trust_region", false, "d")).find("differs"),
            std::string::npos);
  EXPECT_NE(rejected(OptionSpec::Bool("tolerance", false, "d")).find("common"), std::string::npos);
  EXPECT_NE(rejected(OptionSpec::Bool("Gain", false, "d")).find("snake_case"), std::string::npos);
  EXPECT_NE(rejected(OptionSpec::Int("gain", 5, 0, 1, "d")).find("default"), std::string::npos);
  EXPECT_EQ(
      rejected(OptionSpec::Choice("trust_region", "dogleg", {"lm", "dogleg"}, "d").Labelled()),
      "");  // the same option, another default and doc
  EXPECT_EQ(SolverNames().size(), 5u);
}

}  // namespace
}  // namespace jb
