// SPDX-License-Identifier: MIT
#include "models/load_lumping.h"

#include "models/quadrature.h"

namespace jb {

Vec3 PolynomialAt(const std::vector<Vec3>& c, double xi) {
  Vec3 d = Vec3::Zero();
  for (auto k = c.rbegin(); k != c.rend(); ++k) d = d * xi + *k;
  return d;
}

Vec3 DensityAt(const LoadSpec& load, double xi) {
  return load.polynomial_W.empty() ? load.value_W : PolynomialAt(load.polynomial_W, xi);
}

std::vector<Vec3> LumpedDensity(const LoadSpec& load, double length, int elements) {
  const int degree = load.polynomial_W.empty() ? 0 : static_cast<int>(load.polynomial_W.size()) - 1;
  const QuadratureRule rule = GaussLegendre01((degree + 3) / 2);
  const double h = length / elements;
  std::vector<Vec3> nodal(elements + 1, Vec3::Zero());
  for (int e = 0; e < elements; ++e)
    for (size_t g = 0; g < rule.t.size(); ++g) {
      const double t = rule.t[g];
      const Vec3 d = rule.w[g] * h * DensityAt(load, (e + t) / elements);
      nodal[e] += (1 - t) * d;
      nodal[e + 1] += t * d;
    }
  return nodal;
}

}  // namespace jb
