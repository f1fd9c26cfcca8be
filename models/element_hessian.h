// SPDX-License-Identifier: MIT
// The stiffness of one element: the Hessian of its potential (models/element.h,
// ElementPotential) in the tangent coordinates of its two nodes, at the retraction of
// models/problem.h (dr, and q <- exp(omega) q). Output g[12] (as ElementGradient,
// models/element_gradient.h) and H[12 x 12] row-major, symmetric, columns dr_0, omega_0, dr_1,
// omega_1; returns the potential.
//
//   ElementHessian:   the closed forms below, for the midpoint rule and the helicoidal kinematics.
//   ElementHessianAD: one level of ceres::Jet over the analytic gradient, 9 directions (d = r_1 -
//                     r_0, omega_0, omega_1: the potential depends on the positions only through
//                     d). The oracle of the closed forms (tests/models/element_hessian_test.cc).
//
// Closed form (midpoint). With F(xi) the potential at Retract(x, xi) and G the spatial tangent
// gradient of element_gradient.h, Hess F(0) = DG + 1/2 [G_omega]^ on the two rotation blocks
// (grad F(xi) = J_l(xi)^T G, J_l(xi)^T = I - xi^/2 + O(xi^2)), DG the first variation of G's
// formula under dr_k, delta R_k = omega_k^ R_k. That sum is symmetric and [G_omega]^ is
// antisymmetric, so Hess F(0) = sym(DG), which is what the closed forms compute. Every quantity of
// that formula varies linearly in (delta d, omega_0, omega_1) through 3 x 9 matrices (S_0 = [0 I
// 0], S_w = [0 -I I]):
//   a = R_0^T (omega_1 - omega_0),             delta phi = J^-1 a,       J = J_l(phi) (= T(phi))
//   omega_e = omega_0 + R_0 B R_0^T S_w x,     B = (I + exp(phi^/2))^-1 = 1/2 J_l(phi/2) J^-1
//   delta v = R_e^T (delta d + d x omega_e) / h,   delta N_W = omega_e x N_W + R_e C delta v
//   delta A = delta N_W x d + N_W x delta d
//   mu = R_0 J^-T y, y = m - R_0^T M_W:   delta y = D delta phi / h + R_0^T (omega_0 x M_W),
//     delta (J^-T y) = J^-T (delta y + Z(-phi, J^-T y) delta phi)   (d J^-1(psi) y / d psi =
//     -J^-1(psi) Z(psi, J^-1(psi) y), Z(psi, u) = d(J_l(psi) u)/d psi, element_gradient.h),
//     delta mu = omega_0 x mu + R_0 delta (J^-T y)
//   beta = R_0 u, u = B^T c, c = R_0^T A:  delta c = R_0^T (delta A + A x omega_0),
//     delta u = B^T delta c - 1/2 B^T ((c - u) x J_l(-phi/2) delta phi)   (B^T = (I + E)^-1,
//     E = exp(-phi^/2), E u = c - u, d(E u)/d phi = 1/2 (E u)^ J_l(-phi/2)),
//     delta beta = omega_0 x beta + R_0 delta u
//   delta rot_W = omega_0 x rot_W + R_0 delta phi
// and G: g_r1 = N_W - n_W = -g_r0, g_w1 = mu + beta, g_w0 = A - mu - rot_W x M_W - beta.
//
// Closed form (helicoidal). Same scheme; v = J^-1 b, b = R_0^T d / h, s = J^-T sigma, N_W = R_0 s,
// mu = R_0 J^-T y', y' = m - R_0^T M_W - h z, z = Zv^T s, Zv = Z(phi, v); no beta:
//   delta b = R_0^T (delta d + d x omega_0) / h,   delta v = J^-1 (delta b - Zv delta phi)
//   delta s = J^-T (C delta v + Z(-phi, s) delta phi),   delta N_W = omega_0 x N_W + R_0 delta s
//   delta z = Zv^T delta s - Z(-phi, s)^T delta v + Hf delta phi,
//     (z = grad_phi f, f = s . J(phi) v; d z / d v = -Z(-phi, s)^T, since grad_v f = J(-phi) s),
//     Hf = Hess_phi f = c phi^T + phi (grad k)^T + gamma (v s^T + s v^T - 2 (v.s) I) + k I,
//     c = alpha'/t (v x s) + gamma'/t l,   l = (phi.s) v + (phi.v) s - 2 (v.s) phi,
//     k = alpha'/t (phi x v).s + gamma'/t (phi x (phi x v)).s,
//     grad k = (alpha''/t (phi x v).s + gamma''/t (phi x (phi x v)).s) phi + c,
//     with alpha''/t, gamma''/t the derivatives of alpha'/t, gamma'/t over t
//   delta mu = omega_0 x mu + R_0 J^-T (delta y' + Z(-phi, J^-T y') delta phi),
//   delta y' = D delta phi / h + R_0^T (omega_0 x M_W) - h delta z;
// G: g_r1 = N_W - n_W = -g_r0, g_w1 = mu, g_w0 = A - mu - rot_W x M_W.
#pragma once

#include "models/element.h"
#include "models/lanes.h"

namespace jb {

double ElementHessian(const ElementData& d, const double* r0, const double* q0, const double* r1,
                      const double* q1, double* g, double* H);
// The first variation DG of the spatial tangent gradient G (the header's blocks), 12 x 12
// row-major, columns dr_0, omega_0, dr_1, omega_1 (delta d = dr_1 - dr_0), without the
// retraction's 1/2 [G_omega]^ on the two rotation blocks: Hess = sym(DG). For an
// element whose node 0 is a map of other unknowns (a support's or a joint's frame,
// models/tangent_model.cc) the Hessian is M^T DG M plus the map's own second order, M its
// tangent map. g and the return value as ElementHessian.
double ElementVariation(const ElementData& d, const double* r0, const double* q0, const double* r1,
                        const double* q1, double* g, double* DG);
double ElementHessianAD(const ElementData& d, const double* r0, const double* q0, const double* r1,
                        const double* q1, double* g, double* H);

// Four interior elements at once: the closed forms on the four-lane scalar of models/lanes.h
// (one AVX register), each element's values in its lane. d[k] and the nodes' values r0[k],
// q0[k], r1[k], q1[k] of element k; its potential into e[k], its g and H into g[k], H[k] (as
// ElementHessian). False when the four cannot share the lanes: their data other than the loads
// n_W, M_W differ (h, C, D, u0, kinematics), or a series threshold or a sign flip of the closed
// forms falls differently on them (LanesDiverged). Then nothing written is to be used, and the
// caller computes the four with ElementHessian.
bool ElementHessian4(const ElementData* const d[4], const double* const r0[4],
                     const double* const q0[4], const double* const r1[4],
                     const double* const q1[4], double e[4], double (*g)[12], double (*H)[144]);
// The same with the output left in the lanes: element k's potential, g and H (row-major) in lane
// k of e, g[12] and H[144], for a caller that reads each element's entries from its lane (the
// assembly's scatter, models/tangent_model.cc) without first transposing them.
bool ElementHessianLanes(const ElementData* const d[4], const double* const r0[4],
                         const double* const q0[4], const double* const r1[4],
                         const double* const q1[4], Lanes* e, Lanes* g, Lanes* H);

}  // namespace jb
