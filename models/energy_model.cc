// SPDX-License-Identifier: MIT
#include "models/energy_model.h"

#include "models/terms.h"

namespace jb {

Eigen::Matrix<double, 4, 3> QuaternionTangentMap(const double* q) {
  Eigen::Matrix<double, 4, 3> J;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  J << -x, -y, -z, w, z, -y, -z, w, x, y, -x, w;
  return 0.5 * J;
}

EnergyModel::EnergyModel(const Problem& problem) : problem_(problem) {
  for (const Term& t : problem.terms()) costs_.push_back(MakePotentialCost(problem, t));
  offset_ = RawEnergy(problem.x_ref());
  num_energy_evaluations = 0;
}

void EnergyModel::TermParameters(int t, const VecX& x, const double** params) const {
  const Term& term = problem_.terms()[t];
  for (size_t i = 0; i < term.blocks.size(); ++i)
    params[i] = x.data() + problem_.blocks()[term.blocks[i]].offset;
}

double EnergyModel::RawEnergy(const VecX& x) const {
  ++num_energy_evaluations;
  return ChainPotential(problem_, x);  // the cost functions' values to rounding, without them
}

double EnergyModel::Energy(const VecX& x) const { return RawEnergy(x) - offset_; }

double EnergyModel::Gradient(const VecX& x, VecX* g) const {
  ++num_gradient_evaluations;
  g->setZero(problem_.tangent_size());
  const auto& blocks = problem_.blocks();
  double e = 0;
  const double* params[8];
  double jac_storage[8][4];
  double* jacobians[8];
  for (int i = 0; i < 8; ++i) jacobians[i] = jac_storage[i];
  for (size_t t = 0; t < costs_.size(); ++t) {
    const Term& term = problem_.terms()[t];
    TermParameters(static_cast<int>(t), x, params);
    double r = 0;
    costs_[t]->Evaluate(params, &r, jacobians);
    e += r;
    for (size_t i = 0; i < term.blocks.size(); ++i) {
      const Block& b = blocks[term.blocks[i]];
      if (b.kind == BlockKind::kQuaternion) {
        const Eigen::Map<const Eigen::Vector4d> dq(jac_storage[i]);
        g->segment<3>(b.tangent_offset) += QuaternionTangentMap(params[i]).transpose() * dq;
      } else {
        for (int k = 0; k < b.size; ++k) (*g)[b.tangent_offset + k] += jac_storage[i][k];
      }
    }
  }
  return e - offset_;
}

}  // namespace jb
