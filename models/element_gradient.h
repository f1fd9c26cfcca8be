// SPDX-License-Identifier: MIT
// Analytic gradient of the element potential of models/element.h in the tangent coordinates of
// the two nodes, templated on the scalar. Its first variation is the element stiffness
// (models/element_hessian.h: in closed form for both kinematics; one level of forward
// differentiation, ceres::Jet, is the test oracle). The strains
// and the energy density are those of element.h (ComputeStrains, EnergyDensity): only their first
// variation is written here, and tests/models/element_gradient_test.cc checks it against automatic
// differentiation of ElementPotential.
//
// Tangent coordinates of a node (models/problem.h): dr (spatial), and the spatial rotation
// vector omega of q <- exp(omega) q. Output g[0..12) = dE/dr_0, dE/domega_0, dE/dr_1, dE/domega_1.
//
// Derivation. phi = log(R_0^T R_1) (material, R_0 frame), kappa = phi / h. With
// a = R_0^T (omega_1 - omega_0), R_0^T R_1 is perturbed on the left by a, so
//   delta phi = J_l^-1(phi) a,        J_l(phi) = int_0^1 exp(t phi^) dt  (= T of element.h)
//   delta rot_W = omega_0 x R_0 phi + R_0 J_l^-1(phi) a            (rot_W = R_0 phi).
// Midpoint rule: R_e = R_0 exp(phi/2) turns by omega_e = omega_0 + R_0 B R_0^T (omega_1 -
// omega_0), B = 1/2 J_l(phi/2) J_l^-1(phi) (= (I + exp(phi/2))^-1, from J_l(2 psi) =
// 1/2 (I + exp psi) J_l(psi)), and v = R_e^T d / h, d = r_1 - r_0, varies by
// delta v = R_e^T (delta d + d x omega_e) / h.
// Helicoidal: v = J_l^-1(phi) b, b = R_0^T d / h, so delta v = J_l^-1(phi) (delta b - Z delta phi)
// with Z = d(J_l(phi) v)/d phi at fixed v, delta b = R_0^T (delta d + d x omega_0) / h.
// With the stresses sigma = C (v - e_3) and m = D (kappa - u0) (material), the variation of
// h w - n_W.d - M_W.rot_W gives, N_W the spatial force of the element
// (midpoint: R_e sigma; helicoidal: R_0 J_l^-T sigma) and A = N_W x d:
//   dE/dr_1 = N_W - n_W = -dE/dr_0,
//   mu = R_0 J_l^-T(phi) (m - R_0^T M_W [- h Z^T J_l^-T sigma, helicoidal]),
//   dE/domega_1 = mu [+ R_0 B^T R_0^T A, midpoint],
//   dE/domega_0 = A - mu - (R_0 phi) x M_W [- R_0 B^T R_0^T A, midpoint].
// J_l^-T(phi) = J_l^-1(-phi) and J_l(phi)^T = J_l(-phi): element.h's ApplyInverseT and
// ApplyTransposeT with the sign of phi chosen accordingly.
#pragma once

#include "models/element.h"

namespace jb {

// Z(phi, v)^T s for Z = d(J_l(phi) v)/d phi, J_l = I + alpha phi^ + gamma phi^2 (element.h):
//   Z^T s = alpha v x s + gamma ((phi.s) v + (phi.v) s - 2 (v.s) phi)
//           + phi ((alpha'/t) (phi x v).s + (gamma'/t) (phi x (phi x v)).s),
// alpha'/t = (t sin t - 2 (1 - cos t)) / t^4, gamma'/t = (t (1 - cos t) - 3 (t - sin t)) / t^5.
// Below t^2 = kZSeriesT2 (that of T's coefficients, element.h) the series to t^16 (truncation
// below 1e-20 relative there; python3-sympy) replace the closed forms, which lose about
// eps / t^4 relative to cancellation (1e-11 at t = 0.2, 4e-15 at 0.5).
inline constexpr double kZSeriesT2 = kTSeriesT2;

// alpha, gamma, alpha'/t and gamma'/t of Z (above), from t2 = t^2.
template <typename T>
inline void ZCoefficients(const T& t2, T* alpha, T* gamma, T* dalpha, T* dgamma) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (t2 < T(kZSeriesT2)) {
    static constexpr double da[9] = {-1.0 / 12.0,
                                     1.0 / 180.0,
                                     -1.0 / 6720.0,
                                     1.0 / 453600.0,
                                     -1.0 / 47900160.0,
                                     1.0 / 7264857600.0,
                                     -1.0 / 1494484992000.0,
                                     1.0 / 400148356608000.0,
                                     -1.0 / 135161222676480000.0};
    static constexpr double dg[9] = {-1.0 / 60.0,
                                     1.0 / 1260.0,
                                     -1.0 / 60480.0,
                                     1.0 / 4989600.0,
                                     -1.0 / 622702080.0,
                                     1.0 / 108972864000.0,
                                     -1.0 / 25406244864000.0,
                                     1.0 / 7602818775552000.0,
                                     -1.0 / 2838385676206080000.0};
    TCoefficients(t2, alpha, gamma);
    *dalpha = Horner(da, t2);
    *dgamma = Horner(dg, t2);
  } else {
    const T t = sqrt(t2), c = cos(t), sn = sin(t);
    *alpha = (T(1) - c) / t2;
    *gamma = (t - sn) / (t2 * t);
    *dalpha = (t * sn - T(2) * (T(1) - c)) / (t2 * t2);
    *dgamma = (t * (T(1) - c) - T(3) * (t - sn)) / (t2 * t2 * t);
  }
}

template <typename T>
inline void ApplyTransposeZ(const T* phi, const T* v, const T* s, T* out) {
  T alpha, gamma, dalpha, dgamma;
  ZCoefficients(Dot3(phi, phi), &alpha, &gamma, &dalpha, &dgamma);
  T vxs[3], pxv[3], ppv[3];
  Cross(v, s, vxs);
  Cross(phi, v, pxv);
  Cross(phi, pxv, ppv);
  const T ps = Dot3(phi, s), pv = Dot3(phi, v), vs = Dot3(v, s);
  const T k = dalpha * Dot3(pxv, s) + dgamma * Dot3(ppv, s);
  for (int i = 0; i < 3; ++i)
    out[i] = alpha * vxs[i] + gamma * (ps * v[i] + pv * s[i] - T(2) * vs * phi[i]) + k * phi[i];
}

// The element potential (element.h, ElementPotential) and its gradient g[12] (header comment).
template <typename T>
inline T ElementGradient(const ElementData& d, const T* r0, const T* q0_in, const T* r1,
                         const T* q1_in, T* g) {
  static_assert(!kIsLanes<T>,
                "reads d.n_W and d.M_W: one element's loads, not per lane (models/lanes.h)");
  const ElementStrains<T> s = ComputeStrains(d.kinematics, d.h, r0, q0_in, r1, q1_in);
  T q0[4];
  QuatNormalize(q0_in, q0);
  const bool midpoint = d.kinematics == Kinematics::kMidpoint;
  T phi[3], mphi[3], dr[3], sigma[3], m[3], n_W[3], M_W[3];
  for (int i = 0; i < 3; ++i) {
    phi[i] = T(d.h) * s.kappa[i];
    mphi[i] = -phi[i];
    dr[i] = r1[i] - r0[i];
    sigma[i] = T(d.C[i]) * (s.v[i] - T(i == 2 ? 1.0 : 0.0));
    m[i] = T(d.D[i]) * (s.kappa[i] - T(d.u0[i]));
    n_W[i] = T(d.n_W[i]);
    M_W[i] = T(d.M_W[i]);
  }
  // Translational part: the element's spatial force N_W.
  T N_W[3], s_mat[3];
  if (midpoint) {
    QuatRotate(s.q_e, sigma, N_W);
  } else {
    ApplyInverseT(mphi, sigma, s_mat);  // J_l^-T sigma
    QuatRotate(q0, s_mat, N_W);
  }
  // Rotational part: mu = R_0 J_l^-T (m - R_0^T M [- h Z^T s_mat]).
  T M_mat[3], m_eff[3], mu_mat[3], mu[3];
  QuatRotateInverse(q0, M_W, M_mat);
  for (int i = 0; i < 3; ++i) m_eff[i] = m[i] - M_mat[i];
  if (!midpoint) {
    T zs[3];
    ApplyTransposeZ(phi, s.v, s_mat, zs);
    for (int i = 0; i < 3; ++i) m_eff[i] -= T(d.h) * zs[i];
  }
  ApplyInverseT(mphi, m_eff, mu_mat);
  QuatRotate(q0, mu_mat, mu);
  T A[3], phixM[3], beta[3] = {T(0), T(0), T(0)};
  Cross(N_W, dr, A);
  Cross(s.rot_W, M_W, phixM);
  if (midpoint) {  // beta = R_0 B^T R_0^T A, B^T = 1/2 J_l^-1(-phi) J_l(-phi/2)
    T c[3], half[3], c1[3], c2[3];
    QuatRotateInverse(q0, A, c);
    for (int i = 0; i < 3; ++i) half[i] = T(0.5) * phi[i];
    ApplyTransposeT(half, c, c1);
    ApplyInverseT(mphi, c1, c2);
    for (int i = 0; i < 3; ++i) c2[i] *= T(0.5);
    QuatRotate(q0, c2, beta);
  }
  for (int i = 0; i < 3; ++i) {
    g[6 + i] = N_W[i] - n_W[i];
    g[i] = -g[6 + i];
    g[9 + i] = mu[i] + beta[i];
    g[3 + i] = A[i] - mu[i] - phixM[i] - beta[i];
  }
  T e = T(d.h) * EnergyDensity(d, s);
  for (int i = 0; i < 3; ++i) e -= n_W[i] * dr[i] + M_W[i] * s.rot_W[i];
  return e;
}

}  // namespace jb
