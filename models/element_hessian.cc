// SPDX-License-Identifier: MIT
#include "models/element_hessian.h"

#include <ceres/jet.h>

#include <cmath>
#include <utility>

#include "models/element_gradient.h"
#include "models/element_hessian_closed_form.h"
#include "models/lanes.h"

namespace jb {
namespace {

constexpr int K = 12;

// flatten: every Eigen product and helper inlined into one body (GCC otherwise keeps about 30
// small out-of-line loops; ElementStiffness, bench/micro/stiffness_benchmark.cc).
[[gnu::flatten]] double MidpointHessian(const ElementData& d, const double* r0, const double* q0,
                                        const double* r1, const double* q1, double* g, double* H,
                                        bool variation) {
  return closed_form::MidpointHessian(d, r0, q0, r1, q1, g, H, variation);
}

[[gnu::flatten]] double HelicoidalHessian(const ElementData& d, const double* r0, const double* q0,
                                          const double* r1, const double* q1, double* g, double* H,
                                          bool variation) {
  return closed_form::HelicoidalHessian(d, r0, q0, r1, q1, g, H, variation);
}

// The closed forms on four lanes (models/lanes.h), flattened as above.
[[gnu::flatten]] Lanes MidpointHessian4(const ElementData& d,
                                        const closed_form::ElementLoads<Lanes>& loads,
                                        const Lanes* r0, const Lanes* q0, const Lanes* r1,
                                        const Lanes* q1, Lanes* g, Lanes* H) {
  return closed_form::MidpointHessian(d, loads, r0, q0, r1, q1, g, H, false);
}

[[gnu::flatten]] Lanes HelicoidalHessian4(const ElementData& d,
                                          const closed_form::ElementLoads<Lanes>& loads,
                                          const Lanes* r0, const Lanes* q0, const Lanes* r1,
                                          const Lanes* q1, Lanes* g, Lanes* H) {
  return closed_form::HelicoidalHessian(d, loads, r0, q0, r1, q1, g, H, false);
}

// An interior element depends on the positions only through d = r_1 - r_0 (translation
// invariance of (5) and of the load term n . (r_1 - r_0)), so one level of forward
// differentiation needs 9 directions, not 12: d (seeded on r_1, r_0 constant), omega_0,
// omega_1. Then d/dr_0 = -d/dd and d/dr_1 = d/dd.
using JetI =
    ceres::Jet<double, 12>;  // 9 used: 12 keeps the AVX packets full (9 or 10: 2.6x slower)

}  // namespace

double ElementHessianAD(const ElementData& d, const double* r0_in, const double* q0_in,
                        const double* r1_in, const double* q1_in, double* g_out, double* H) {
  JetI r0[3], r1[3], q0[4], q1[4];
  for (int i = 0; i < 3; ++i) {
    r0[i] = JetI(r0_in[i]);
    r1[i] = JetI(r1_in[i], i);
  }
  auto seed_rotation = [](const double* qin, int direction, JetI* q) {
    const JetI xi[3] = {JetI(0.0, direction), JetI(0.0, direction + 1), JetI(0.0, direction + 2)};
    const JetI qx[4] = {JetI(qin[0]), JetI(qin[1]), JetI(qin[2]), JetI(qin[3])};
    JetI e[4];
    QuatExp(xi, e);
    QuatMul(e, qx, q);
  };
  seed_rotation(q0_in, 3, q0);
  seed_rotation(q1_in, 6, q1);
  JetI g[K];
  const JetI e = ElementGradient(d, r0, q0, r1, q1, g);
  for (const auto& [slot, direction] : {std::pair{3, 3}, std::pair{9, 6}}) {  // J_l(xi)^T G(xi)
    const JetI xi[3] = {JetI(0.0, direction), JetI(0.0, direction + 1), JetI(0.0, direction + 2)};
    JetI out[3];
    ApplyTransposeT(xi, g + slot, out);
    for (int i = 0; i < 3; ++i) g[slot + i] = out[i];
  }
  // Local column c -> (direction, sign): r_0 -> -d, omega_0, r_1 -> d, omega_1.
  constexpr int kDirection[K] = {0, 1, 2, 3, 4, 5, 0, 1, 2, 6, 7, 8};
  constexpr double kSign[K] = {-1, -1, -1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  for (int i = 0; i < K; ++i) {
    g_out[i] = g[i].a;
    for (int c = 0; c < K; ++c) H[i * K + c] = kSign[c] * g[i].v[kDirection[c]];
  }
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < i; ++j) H[i * K + j] = H[j * K + i] = 0.5 * (H[i * K + j] + H[j * K + i]);
  return e.a;
}

double ElementHessian(const ElementData& d, const double* r0, const double* q0, const double* r1,
                      const double* q1, double* g, double* H) {
  if (d.kinematics == Kinematics::kMidpoint) return MidpointHessian(d, r0, q0, r1, q1, g, H, false);
  return HelicoidalHessian(d, r0, q0, r1, q1, g, H, false);
}

bool ElementHessianLanes(const ElementData* const d[4], const double* const r0[4],
                         const double* const q0[4], const double* const r1[4],
                         const double* const q1[4], Lanes* e, Lanes* g, Lanes* H) {
  for (int k = 1; k < kLanes; ++k)
    if (!ShareLanes(*d[0], *d[k])) return false;
  Lanes r0l[3], q0l[4], r1l[3], q1l[4];
  closed_form::ElementLoads<Lanes> loads;
  for (int k = 0; k < kLanes; ++k) {
    for (int i = 0; i < 3; ++i) {
      r0l[i].v[k] = r0[k][i];
      r1l[i].v[k] = r1[k][i];
      loads.n_W[i].v[k] = d[k]->n_W[i];
      loads.M_W[i].v[k] = d[k]->M_W[i];
    }
    for (int i = 0; i < 4; ++i) {
      q0l[i].v[k] = q0[k][i];
      q1l[i].v[k] = q1[k][i];
    }
  }
  ResetLanesDiverged();
  *e = d[0]->kinematics == Kinematics::kMidpoint
           ? MidpointHessian4(*d[0], loads, r0l, q0l, r1l, q1l, g, H)
           : HelicoidalHessian4(*d[0], loads, r0l, q0l, r1l, q1l, g, H);
  return !LanesDiverged();
}

bool ElementHessian4(const ElementData* const d[4], const double* const r0[4],
                     const double* const q0[4], const double* const r1[4],
                     const double* const q1[4], double e[4], double (*g)[12], double (*H)[144]) {
  Lanes el, gl[K], Hl[K * K];
  if (!ElementHessianLanes(d, r0, q0, r1, q1, &el, gl, Hl)) return false;
  for (int k = 0; k < kLanes; ++k) {
    e[k] = el.v[k];
    for (int i = 0; i < K; ++i) g[k][i] = gl[i].v[k];
    for (int i = 0; i < K * K; ++i) H[k][i] = Hl[i].v[k];
  }
  return true;
}

double ElementVariation(const ElementData& d, const double* r0, const double* q0, const double* r1,
                        const double* q1, double* g, double* DG) {
  if (d.kinematics == Kinematics::kMidpoint) return MidpointHessian(d, r0, q0, r1, q1, g, DG, true);
  return HelicoidalHessian(d, r0, q0, r1, q1, g, DG, true);
}

}  // namespace jb
