// SPDX-License-Identifier: MIT
// Gauss-Legendre quadrature on [0, 1]: n points t_i and weights w_i with
// sum_i w_i p(t_i) = int_0^1 p(t) dt for every polynomial p of degree <= 2n - 1. The nodes are
// the roots of the Legendre polynomial P_n on [-1, 1] (Newton from Tricomi's estimate
// cos(pi (i - 1/4) / (n + 1/2)), to machine precision), mapped to [0, 1].
#pragma once

#include <cmath>
#include <vector>

namespace jb {

struct QuadratureRule {
  std::vector<double> t, w;  // on [0, 1], t increasing
};

inline QuadratureRule GaussLegendre01(int n) {
  QuadratureRule rule;
  rule.t.resize(n);
  rule.w.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;  // P_0, P_1; the recurrence gives P_n and P_{n-1}
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1;
      dp = n * (x * p1 - p0) / (x * x - 1);  // P_n'(x)
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // Root i of P_n, decreasing in x: stored increasing in t = (1 - x) / 2.
    rule.t[i] = (1 - x) / 2;
    rule.w[i] = 1 / ((1 - x * x) * dp * dp);  // 2 / ((1 - x^2) P_n'^2), times 1/2 for [0, 1]
  }
  return rule;
}

}  // namespace jb
