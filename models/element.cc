// SPDX-License-Identifier: MIT
#include "models/element.h"

#include "models/lanes.h"

namespace jb {

bool ElementPotential4(const ElementData* const d[4], const double* const r0[4],
                       const double* const q0[4], const double* const r1[4],
                       const double* const q1[4], double e[4]) {
  for (int k = 1; k < kLanes; ++k)
    if (!ShareLanes(*d[0], *d[k])) return false;
  Lanes r0l[3], q0l[4], r1l[3], q1l[4], n_W[3], M_W[3];
  for (int k = 0; k < kLanes; ++k) {
    for (int i = 0; i < 3; ++i) {
      r0l[i].v[k] = r0[k][i];
      r1l[i].v[k] = r1[k][i];
      n_W[i].v[k] = d[k]->n_W[i];
      M_W[i].v[k] = d[k]->M_W[i];
    }
    for (int i = 0; i < 4; ++i) {
      q0l[i].v[k] = q0[k][i];
      q1l[i].v[k] = q1[k][i];
    }
  }
  ResetLanesDiverged();
  const Lanes el = ElementPotential(*d[0], n_W, M_W, r0l, q0l, r1l, q1l);
  if (LanesDiverged()) return false;
  for (int k = 0; k < kLanes; ++k) e[k] = el.v[k];
  return true;
}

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
