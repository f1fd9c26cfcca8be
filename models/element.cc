// SPDX-License-Identifier: MIT
#include "models/element.h"

namespace jb {

double ElementSquaresConstant(const ElementData& d) {
  const double n = d.n_W.norm(), c = d.C.minCoeff();
  double k = -0.5 * n * n / c - n;
  if (d.kinematics == Kinematics::kHelicoidal) k -= n;  // the shift sqrt(2(rho - lb + |n|))
  if (d.HasMoment()) {
    const double M = d.M_W.norm();
    k += -0.5 * M * M / d.D.minCoeff() - M * d.u0.norm();
  }
  return d.h * k;
}

}  // namespace jb
