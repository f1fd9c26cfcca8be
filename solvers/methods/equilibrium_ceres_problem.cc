// SPDX-License-Identifier: MIT
#include "solvers/methods/equilibrium_ceres_problem.h"

#include <ceres/ceres.h>

#include "solvers/methods/ceres_common.h"
#include "solvers/methods/weak_form_rows.h"

namespace jb {
namespace {

// Residual block of unknown block b: copies its rows from the assembled system.
class RowCost : public ceres::CostFunction {
 public:
  RowCost(const Problem& problem, const WeakFormRows* system, int b) : system_(system), b_(b) {
    set_num_residuals(problem.blocks()[b].tangent_size);
    for (int c : system->reads(b))
      mutable_parameter_block_sizes()->push_back(problem.blocks()[c].size);
  }
  bool Evaluate(double const* const* /*parameters: assembled from *x*/, double* residuals,
                double** jacobians) const override {
    if (system_->stale() || (jacobians != nullptr && !system_->has_jacobian())) return false;
    Eigen::Map<VecX>(residuals, num_residuals()) = system_->residual(b_);
    if (jacobians == nullptr) return true;
    for (size_t k = 0; k < system_->reads(b_).size(); ++k) {
      if (jacobians[k] == nullptr) continue;
      const RowMatrix& J = system_->jacobian(b_, static_cast<int>(k));
      Eigen::Map<RowMatrix>(jacobians[k], J.rows(), J.cols()) = J;
    }
    return true;
  }

 private:
  const WeakFormRows* system_;
  int b_;
};

// Assembles the system once per evaluation point (Ceres has written the point into *x).
class AssembleAtEvaluationPoint : public ceres::EvaluationCallback {
 public:
  AssembleAtEvaluationPoint(WeakFormRows* system, const VecX* x) : system_(system), x_(x) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    if (new_evaluation_point || system_->stale() ||
        (evaluate_jacobians && !system_->has_jacobian()))
      system_->Assemble(*x_, evaluate_jacobians);
  }

 private:
  WeakFormRows* system_;
  const VecX* x_;
};

}  // namespace

struct EquilibriumCeresProblem::Impl {
  Impl(const Problem& p, VecX* x) : problem(p), x(x), system(p), assemble(&system, x) {}
  ceres::Problem::Options Options() {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.evaluation_callback = &assemble;
    return o;
  }

  const Problem& problem;
  VecX* x;
  WeakFormRows system;
  AssembleAtEvaluationPoint assemble;
  ceres::QuaternionManifold quaternion;
  std::vector<std::unique_ptr<RowCost>> costs;
  std::unique_ptr<ceres::Problem> cp;
};

EquilibriumCeresProblem::EquilibriumCeresProblem(const Problem& problem, VecX* x)
    : impl_(std::make_unique<Impl>(problem, x)) {
  impl_->cp = std::make_unique<ceres::Problem>(impl_->Options());
  AddParameterBlocks(problem, x, &impl_->quaternion, impl_->cp.get());
  for (size_t b = 0; b < problem.blocks().size(); ++b) {
    impl_->costs.push_back(std::make_unique<RowCost>(problem, &impl_->system, static_cast<int>(b)));
    std::vector<double*> params;
    for (int c : impl_->system.reads(static_cast<int>(b)))
      params.push_back(x->data() + problem.blocks()[c].offset);
    impl_->cp->AddResidualBlock(impl_->costs.back().get(), nullptr, params);
  }
}

EquilibriumCeresProblem::~EquilibriumCeresProblem() = default;

ceres::Problem& EquilibriumCeresProblem::ceres_problem() { return *impl_->cp; }

void EquilibriumCeresProblem::Hold(int block) {
  impl_->cp->SetParameterBlockConstant(impl_->x->data() + impl_->problem.blocks()[block].offset);
  impl_->system.set_held(block, true);
}

void EquilibriumCeresProblem::Release(int block) {
  impl_->cp->SetParameterBlockVariable(impl_->x->data() + impl_->problem.blocks()[block].offset);
  impl_->system.set_held(block, false);
}

bool EquilibriumCeresProblem::IsHeld(int block) const { return impl_->system.held(block); }

long EquilibriumCeresProblem::num_residual_assemblies() const {
  return impl_->system.residual_assemblies;
}

long EquilibriumCeresProblem::num_jacobian_assemblies() const {
  return impl_->system.jacobian_assemblies;
}

}  // namespace jb
