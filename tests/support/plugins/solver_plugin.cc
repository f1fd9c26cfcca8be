// SPDX-License-Identifier: MIT
// libjb_plugin_solver.so: a solver plug-in, `restarted-newton`, with an option of its own
// (`passes`, hence the flag --passes once the plug-in is loaded): newton-rtr run `passes`
// times, each from the last one's state (tests/models/plugin_test.cc).
#include <memory>

#include "models/plugin.h"
#include "solvers/solver.h"

namespace {

class RestartedNewton : public jb::Solver {
 public:
  std::string Name() const override { return "restarted-newton"; }
  std::string Description() const override {
    return "newton-rtr, run `passes` times from its own result (a test plug-in)";
  }
  std::vector<jb::OptionSpec> OptionSpecs() const override {
    return {jb::OptionSpec::Int("passes", 1, 1, 10, "newton-rtr runs, each from the last state")};
  }

 private:
  void DoSolve(const jb::Problem& problem, const jb::SolverOptions& options, jb::VecX* x,
               jb::Report* report) const override {
    jb::SolverOptions inner = options;
    inner.values = {};  // newton-rtr has no option `passes`
    const std::unique_ptr<jb::Solver> newton = jb::MakeSolver("newton-rtr");
    for (int i = 0; i < options.Int("passes"); ++i) *report = newton->Solve(problem, inner, x);
    report->solver = Name();
  }
};

void Register() {
  jb::RegisterSolver("restarted-newton", [] { return std::make_unique<RestartedNewton>(); });
}

}  // namespace

JB_PLUGIN("restarted-newton", Register)
