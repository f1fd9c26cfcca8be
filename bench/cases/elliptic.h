// SPDX-License-Identifier: MIT
// Closed forms in elliptic integrals (GSL gsl_sf_ellint_*, which take the modulus k, not
// m = k^2) for the analytic cases (docs/design.md).
//
// Bisshopp & Drucker (1945): an inextensible, unshearable cantilever of length l and bending
// stiffness EI under a transverse dead tip load P, alpha = P l^2 / EI (dimensionless), tip slope
// theta0 with 1 + sin(theta0) = 2 k^2:
//   sqrt(alpha) = K(k) - F(phi1, k),       sin(phi1) = 1 / (k sqrt(2)),
//   tip deflection along the load   / l = 1 - 2 (E(k) - E(phi1, k)) / sqrt(alpha),
//   tip displacement along the beam / l = 1 - sqrt(2 sin(theta0) / alpha)   (towards the clamp).
// The same evaluation as tests/bench/cases/reference/shooting_test.cc, which checks it against
// the published alpha = 1 values (0.30172, 0.05643).
#pragma once

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_ellint.h>

#include <cmath>
#include <functional>

namespace jb::cases {

// Root of f on a bracket [a, b] (f(a) f(b) < 0) by Brent's method (GSL), to 1e-15 absolute.
inline double BrentRoot(const std::function<double(double)>& f, double a, double b) {
  gsl_function F{[](double x, void* p) { return (*static_cast<decltype(&f)>(p))(x); },
                 const_cast<void*>(static_cast<const void*>(&f))};
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, a, b);
  double x = 0.5 * (a + b);
  for (int i = 0; i < 200; ++i) {
    gsl_root_fsolver_iterate(s);
    x = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-15,
                               0) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(s);
  return x;
}

struct ElasticaTip {
  double deflection;  // along the load, / l
  double shortening;  // along the undeformed beam, towards the clamp, / l
  double theta0;      // tip slope, rad
};

// alpha = P l^2 / EI > 0.
inline ElasticaTip BisshoppDrucker(double alpha) {
  auto phi1 = [](double k) { return std::asin(1 / (k * M_SQRT2)); };
  auto g = [&](double k) {
    return gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE) - gsl_sf_ellint_F(phi1(k), k, GSL_PREC_DOUBLE) -
           std::sqrt(alpha);
  };
  const double k = BrentRoot(g, M_SQRT1_2 * (1 + 1e-15), 1 - 1e-15);
  const double E =
      gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE) - gsl_sf_ellint_E(phi1(k), k, GSL_PREC_DOUBLE);
  const double sin_theta0 = 2 * k * k - 1;
  return {1 - 2 * E / std::sqrt(alpha), 1 - std::sqrt(2 * sin_theta0 / alpha),
          std::asin(sin_theta0)};
}

}  // namespace jb::cases
