// SPDX-License-Identifier: MIT
// Distributed loads along a beam, lumped to its nodes.
//
// A density (force per length, or moment per length) d(s) = sum_k c_k (s / l)^k, in world
// components, on a beam of length l with N elements of length h = l / N and nodes s_n = n h, is
// lumped consistently with the piecewise-linear (hat) functions phi_n of the nodes:
//   D_n = int_0^l phi_n(s) d(s) ds,
// each element's share integrated by Gauss-Legendre with ceil((p + 2) / 2) points for a
// polynomial of degree p, which is exact (phi_n d has degree p + 1). So the nodal loads are
// exactly the work-equivalent loads of the linear interpolation, and the discretisation error
// keeps an expansion in even powers of h (the element's midpoint rule and this lumping are both
// symmetric in each element), which Richardson extrapolation (--extrapolate) needs for order 4.
// A constant density gives the trapezoidal h/2, h, ..., h, h/2 d.
#pragma once

#include <vector>

#include "models/scene/scene.h"
#include "models/types.h"

namespace jb {

// sum_k c[k] xi^k (Horner); 0 for no coefficients.
Vec3 PolynomialAt(const std::vector<Vec3>& c, double xi);

// The density of a distributed load at xi = s / l: its polynomial (LoadSpec::polynomial_W) or,
// when that is empty, the constant value_W.
Vec3 DensityAt(const LoadSpec& load, double xi);

// D_0 ... D_N of the load on a beam of `length` with `elements` elements (unscaled).
std::vector<Vec3> LumpedDensity(const LoadSpec& load, double length, int elements);

}  // namespace jb
