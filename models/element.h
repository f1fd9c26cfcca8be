// SPDX-License-Identifier: MIT
// The one source of truth for the mechanics of an element, templated on the
// scalar. An element e = (n, n+1) of length h carries the discrete strains of docs/design.md:
//   kappa_mat = log(R_n^T R_{n+1}) / h                      (3), material curvature
//   midpoint:   v_mat = R_e^T (r_{n+1} - r_n) / h,  R_e = R_n exp(1/2 log(R_n^T R_{n+1}))  (4)
//   helicoidal: r_{n+1} - r_n = h R_n T(h kappa) v_mat, T the integral of the SO(3) exponential
// and the energy (5), generalised to a diagonal section: h w(kappa, v) with
//   w = 1/2 sum_k C_k (v - e3)_k^2 + 1/2 sum_k D_k (kappa - u0)_k^2.
#pragma once

#include <cmath>

#include "models/lanes.h"
#include "models/rotation.h"
#include "models/scene/scene.h"

namespace jb {

// Data of one element, fixed at assembly. `n_W` is the internal force of the element, known a
// priori for an open chain under dead loads: the sum of the dead forces applied downstream
// (n' + f = 0 of (7) with (10)). `M_W` is the sum of the conservative moments downstream: at the
// nodes after the element on its beam (tip moments, distributed moments' lumped shares) and on
// every later beam.
struct ElementData {
  double h = 0;             // element length, L
  Vec3 C = Vec3::Zero();    // diag(GA1, GA2, EA), F
  Vec3 D = Vec3::Zero();    // diag(EI1, EI2, GJ), F L^2
  Vec3 u0 = Vec3::Zero();   // reference curvature, 1/L
  Vec3 n_W = Vec3::Zero();  // F
  Vec3 M_W = Vec3::Zero();  // F L
  Kinematics kinematics = Kinematics::kMidpoint;

  bool HasMoment() const { return M_W.squaredNorm() > 0; }
};

// Strains of one element. `rot_W` is the spatial rotation vector of the element, R_n h kappa
// (equal to R_e h kappa: the axis of a rotation is fixed by it); `q_e` is the frame in which
// v_mat is measured for the midpoint rule (R_e) and R_n for the helicoidal kinematics.
template <typename T>
struct ElementStrains {
  T kappa[3], v[3], rot_W[3], q_e[4];
};

// Below t^2 = kTSeriesT2 the coefficients of T and T^-1 are their series to t^16 (nine terms in
// t^2, Horner): the closed forms lose about eps / t^2 relative to cancellation (1 - cos t,
// t - sin t, 1 - t/2 cot(t/2)) and their derivatives, which forward differentiation (the test
// oracle, the boundary terms, ceres-energy) takes through them, about eps / t^4. At 0.25 that is
// 4e-15; the series' truncation there is below 1e-19 (python3-sympy, series of the closed forms).
inline constexpr double kTSeriesT2 = 0.25;

template <typename T, int N>
inline T Horner(const double (&c)[N], const T& x) {
  T p = T(c[N - 1]);
  for (int k = N - 2; k >= 0; --k) p = p * x + T(c[k]);
  return p;
}

// beta(t) of T(phi)^-1 = I - phi^ / 2 + beta phi^2: (1 - t sin t / (2 (1 - cos t))) / t^2, 1/12
// at t = 0; t2 = t^2.
template <typename T>
inline T InverseTCoefficient(const T& t2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (t2 < T(kTSeriesT2)) {
    static constexpr double c[9] = {1.0 / 12,
                                    1.0 / 720,
                                    1.0 / 30240,
                                    1.0 / 1209600,
                                    1.0 / 47900160,
                                    691.0 / 1307674368000,
                                    1.0 / 74724249600,
                                    3617.0 / 10670622842880000,
                                    43867.0 / 5109094217170944000};
    return Horner(c, t2);
  }
  const T t = sqrt(t2);
  return (T(1) - t * sin(t) / (T(2) * (T(1) - cos(t)))) / t2;
}

// alpha(t) = (1 - cos t)/t^2 and gamma(t) = (t - sin t)/t^3 of T(phi) = I + alpha phi^ +
// gamma phi^2; t2 = t^2.
template <typename T>
inline void TCoefficients(const T& t2, T* alpha, T* gamma) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (t2 < T(kTSeriesT2)) {
    static constexpr double a[9] = {1.0 / 2,
                                    -1.0 / 24,
                                    1.0 / 720,
                                    -1.0 / 40320,
                                    1.0 / 3628800,
                                    -1.0 / 479001600,
                                    1.0 / 87178291200,
                                    -1.0 / 20922789888000,
                                    1.0 / 6402373705728000};
    static constexpr double g[9] = {1.0 / 6,
                                    -1.0 / 120,
                                    1.0 / 5040,
                                    -1.0 / 362880,
                                    1.0 / 39916800,
                                    -1.0 / 6227020800,
                                    1.0 / 1307674368000,
                                    -1.0 / 355687428096000,
                                    1.0 / 121645100408832000};
    *alpha = Horner(a, t2);
    *gamma = Horner(g, t2);
  } else {
    const T t = sqrt(t2);
    *alpha = (T(1) - cos(t)) / t2;
    *gamma = (t - sin(t)) / (t2 * t);
  }
}

// Inverse of T(phi) = int_0^1 exp(t hat(phi)) dt applied to a:  a - phi x a / 2 + beta phi x
// (phi x a), beta = InverseTCoefficient.
template <typename T>
inline void ApplyInverseT(const T* phi, const T* a, T* out) {
  const T beta = InverseTCoefficient(Dot3(phi, phi));
  T pa[3], ppa[3];
  Cross(phi, a, pa);
  Cross(phi, pa, ppa);
  for (int i = 0; i < 3; ++i) out[i] = a[i] - T(0.5) * pa[i] + beta * ppa[i];
}

// T(phi)^T a = a - alpha phi x a + gamma phi x (phi x a), alpha = (1 - cos t)/t^2,
// gamma = (t - sin t)/t^3.
template <typename T>
inline void ApplyTransposeT(const T* phi, const T* a, T* out) {
  T alpha, gamma;
  TCoefficients(Dot3(phi, phi), &alpha, &gamma);
  T pa[3], ppa[3];
  Cross(phi, a, pa);
  Cross(phi, pa, ppa);
  for (int i = 0; i < 3; ++i) out[i] = a[i] - alpha * pa[i] + gamma * ppa[i];
}

template <typename T>
inline ElementStrains<T> ComputeStrains(Kinematics kin, double h, const T* r0, const T* q0_in,
                                        const T* r1, const T* q1_in) {
  ElementStrains<T> s;
  T q0[4], q1[4], q0c[4], q_rel[4];
  QuatNormalize(q0_in, q0);
  QuatNormalize(q1_in, q1);
  QuatConj(q0, q0c);
  QuatMul(q0c, q1, q_rel);  // R_n^T R_{n+1}
  if (q_rel[0] < T(0))
    for (int i = 0; i < 4; ++i) q_rel[i] = -q_rel[i];
  T phi[3];  // h kappa
  QuatLog(q_rel, phi);
  for (int i = 0; i < 3; ++i) s.kappa[i] = phi[i] / T(h);
  QuatRotate(q0, phi, s.rot_W);
  const T dr[3] = {(r1[0] - r0[0]) / T(h), (r1[1] - r0[1]) / T(h), (r1[2] - r0[2]) / T(h)};
  if (kin == Kinematics::kMidpoint) {
    T half[4];
    QuatHalf(q_rel, half);
    QuatMul(q0, half, s.q_e);
    QuatRotateInverse(s.q_e, dr, s.v);
  } else {
    for (int i = 0; i < 4; ++i) s.q_e[i] = q0[i];
    T a[3];
    QuatRotateInverse(q0, dr, a);
    ApplyInverseT(phi, a, s.v);
  }
  return s;
}

// Energy density w of (5), generalised (per unit length, F).
template <typename T>
inline T EnergyDensity(const ElementData& d, const ElementStrains<T>& s) {
  T w = T(0);
  for (int k = 0; k < 3; ++k) {
    const T e = s.v[k] - T(k == 2 ? 1.0 : 0.0);
    const T b = s.kappa[k] - T(d.u0[k]);
    w += T(0.5 * d.C[k]) * e * e + T(0.5 * d.D[k]) * b * b;
  }
  return w;
}

// Direct element potential h w - n_W . (r_{n+1} - r_n) - M_W . rot_W: the stored energy plus
// the element's share of the load potential -L, after summation by parts (docs/design.md). The
// loads n_W, M_W in the scalar T (per lane on the four-lane scalar, models/lanes.h).
template <typename T>
inline T ElementPotential(const ElementData& d, const T* n_W, const T* M_W, const T* r0,
                          const T* q0, const T* r1, const T* q1) {
  const ElementStrains<T> s = ComputeStrains(d.kinematics, d.h, r0, q0, r1, q1);
  T e = T(d.h) * EnergyDensity(d, s);
  for (int i = 0; i < 3; ++i) e -= n_W[i] * (r1[i] - r0[i]) + M_W[i] * s.rot_W[i];
  return e;
}
template <typename T>
inline T ElementPotential(const ElementData& d, const T* r0, const T* q0, const T* r1,
                          const T* q1) {
  static_assert(!kIsLanes<T>,
                "reads d.n_W and d.M_W: one element's loads, not per lane (models/lanes.h)");
  const T n_W[3] = {T(d.n_W[0]), T(d.n_W[1]), T(d.n_W[2])};
  const T M_W[3] = {T(d.M_W[0]), T(d.M_W[1]), T(d.M_W[2])};
  return ElementPotential(d, n_W, M_W, r0, q0, r1, q1);
}

// The data four elements computed at once in the lanes of models/lanes.h share: all but the
// loads n_W, M_W.
inline bool ShareLanes(const ElementData& a, const ElementData& b) {
  return a.h == b.h && a.C == b.C && a.D == b.D && a.u0 == b.u0 && a.kinematics == b.kinematics;
}

// ElementPotential of four interior elements at once (models/lanes.h), element k's data d[k]
// and nodes' values r0[k] .. q1[k], into e[k]. False, with e not to be used, when they do not
// ShareLanes or a branch falls differently on them (LanesDiverged): then one by one.
bool ElementPotential4(const ElementData* const d[4], const double* const r0[4],
                       const double* const q0[4], const double* const r1[4],
                       const double* const q1[4], double e[4]);

// Number of residuals of the sum-of-squares form of one element.
inline int NumElementSquares(const ElementData& d) {
  const int axial = d.kinematics == Kinematics::kMidpoint ? 9 : 4;
  return axial + (d.HasMoment() ? 9 : 3);
}

// Constant c_e with ElementPotential = 1/2 |ElementSquares|^2 + c_e (docs/design.md).
double ElementSquaresConstant(const ElementData& d);

// Residuals of the exact sum-of-squares form of ElementPotential (docs/design.md); each is a
// smooth function (|n| > 0 enters only as a constant). With w_mat = R_e^T n_W, c = min C_k:
//   midpoint: sqrt(C)(v - e3 - C^-1 w), sqrt(1/c - 1/C_k) w_k, sqrt|n| (n/|n| - d3_e);
//   helicoidal: w_mat = T^T R_n^T n is no longer of norm |n| (|T| <= 1), so the remainder
//     rho = -w.C^-1 w / 2 - w_3 >= rho_lb = -|n|^2/(2c) - |n| is written sqrt(2(rho - rho_lb +
//     |n|)) (bounded away from zero, hence smooth);
//   bending, m_mat = R_e^T M_W, d = min D_k: sqrt(D)(kappa - u0 - D^-1 m),
//     sqrt(1/d - 1/D_k) m_k, sqrt(|M||u0|)(M/|M| - R_e u0/|u0|).
// All residuals carry the factor sqrt(h).
template <typename T>
inline void ElementSquares(const ElementData& d, const T* r0, const T* q0, const T* r1, const T* q1,
                           T* res) {
  static_assert(!kIsLanes<T>,
                "reads d.n_W and d.M_W: one element's loads, not per lane (models/lanes.h)");
  using std::sqrt;
  const ElementStrains<T> s = ComputeStrains(d.kinematics, d.h, r0, q0, r1, q1);
  const T sh = T(std::sqrt(d.h));
  const double c = d.C.minCoeff(), n_norm = d.n_W.norm();
  const T n_W[3] = {T(d.n_W[0]), T(d.n_W[1]), T(d.n_W[2])};
  T w[3];
  if (d.kinematics == Kinematics::kMidpoint) {
    QuatRotateInverse(s.q_e, n_W, w);
  } else {
    T m0[3], phi[3];
    QuatRotateInverse(s.q_e, n_W, m0);
    for (int i = 0; i < 3; ++i) phi[i] = T(d.h) * s.kappa[i];
    ApplyTransposeT(phi, m0, w);
  }
  int k = 0;
  for (int i = 0; i < 3; ++i)
    res[k++] = sh * T(std::sqrt(d.C[i])) * (s.v[i] - T(i == 2 ? 1.0 : 0.0) - w[i] / T(d.C[i]));
  if (d.kinematics == Kinematics::kMidpoint) {
    for (int i = 0; i < 3; ++i) res[k++] = sh * T(std::sqrt(1.0 / c - 1.0 / d.C[i])) * w[i];
    const T e3[3] = {T(0), T(0), T(1)};
    T d3[3];
    QuatRotate(s.q_e, e3, d3);
    for (int i = 0; i < 3; ++i)
      res[k++] = n_norm > 0 ? sh * T(std::sqrt(n_norm)) * (n_W[i] / T(n_norm) - d3[i]) : T(0);
  } else {
    T rho = -w[2];
    for (int i = 0; i < 3; ++i) rho -= T(0.5 / d.C[i]) * w[i] * w[i];
    const double lb = -0.5 * n_norm * n_norm / c - n_norm;
    res[k++] = n_norm > 0 ? sh * sqrt(T(2) * (rho - T(lb) + T(n_norm))) : T(0);
  }
  if (!d.HasMoment()) {
    for (int i = 0; i < 3; ++i) res[k++] = sh * T(std::sqrt(d.D[i])) * (s.kappa[i] - T(d.u0[i]));
    return;
  }
  const double dmin = d.D.minCoeff(), M = d.M_W.norm(), u0n = d.u0.norm();
  const T M_W[3] = {T(d.M_W[0]), T(d.M_W[1]), T(d.M_W[2])};
  T m[3];
  QuatRotateInverse(s.q_e, M_W, m);
  for (int i = 0; i < 3; ++i)
    res[k++] = sh * T(std::sqrt(d.D[i])) * (s.kappa[i] - T(d.u0[i]) - m[i] / T(d.D[i]));
  for (int i = 0; i < 3; ++i) res[k++] = sh * T(std::sqrt(1.0 / dmin - 1.0 / d.D[i])) * m[i];
  T ru0[3] = {T(0), T(0), T(0)};
  if (u0n > 0) {
    const T u0[3] = {T(d.u0[0] / u0n), T(d.u0[1] / u0n), T(d.u0[2] / u0n)};
    QuatRotate(s.q_e, u0, ru0);
  }
  for (int i = 0; i < 3; ++i)
    res[k++] = u0n > 0 ? sh * T(std::sqrt(M * u0n)) * (M_W[i] / T(M) - ru0[i]) : T(0);
}

}  // namespace jb
