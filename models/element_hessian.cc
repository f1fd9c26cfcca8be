// SPDX-License-Identifier: MIT
#include "models/element_hessian.h"

#include <ceres/jet.h>

#include <utility>

#include "models/element_gradient.h"

namespace jb {
namespace {

constexpr int K = 12;

Mat3 Hat(const Vec3& v) {
  Mat3 m;
  m << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return m;
}

Mat3 Rotation(const double* q) {  // w, x, y, z (normalised here, as ElementGradient does)
  return Quat(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// The midpoint closed form of the header, block by block: a 3 x 9 variation X is kept as its
// three 3 x 3 blocks (delta d, omega_0, omega_1), so the selections S_0, S_w cost nothing.
// flatten: every Eigen product and helper inlined into one body (GCC otherwise keeps about 30
// small out-of-line loops; ElementStiffness/midpoint, bench/micro/stiffness_benchmark.cc).
[[gnu::flatten]] double MidpointHessian(const ElementData& d, const double* r0, const double* q0,
                                        const double* r1, const double* q1, double* g, double* H) {
  const ElementStrains<double> s = ComputeStrains(d.kinematics, d.h, r0, q0, r1, q1);
  const Mat3 R0 = Rotation(q0), Re = Rotation(s.q_e);
  const Vec3 phi = d.h * Vec3(s.kappa[0], s.kappa[1], s.kappa[2]);
  const Vec3 v(s.v[0], s.v[1], s.v[2]);
  const Vec3 dr = Vec3(r1[0], r1[1], r1[2]) - Vec3(r0[0], r0[1], r0[2]);
  const double t2 = phi.squaredNorm();
  // J^-1 = I - phi^/2 + b phi^2; T(phi/2) = I + a_h phi^/2 + g_h phi^2/4; Z's coefficients.
  const double b = InverseTCoefficient(t2);
  double a_h, g_h, za, zg, zda, zdg;
  TCoefficients(0.25 * t2, &a_h, &g_h);
  ZCoefficients(t2, &za, &zg, &zda, &zdg);
  const Mat3 P1 = Hat(phi), P2 = P1 * P1;
  const Mat3 Jinv = Mat3::Identity() - 0.5 * P1 + b * P2;
  const Mat3 JinvT = Jinv.transpose();
  const Mat3 Th = Mat3::Identity() + 0.5 * a_h * P1 + 0.25 * g_h * P2;  // T(phi/2)
  const Mat3 B = 0.5 * Th * Jinv;                                       // (I + exp(phi^/2))^-1

  const Vec3 sigma = d.C.cwiseProduct(v - Vec3::UnitZ());
  const Vec3 m = d.D.cwiseProduct(phi / d.h - d.u0);
  const Vec3 N = Re * sigma, A = N.cross(dr), rot = R0 * phi;
  const Vec3 y = m - R0.transpose() * d.M_W;
  const Vec3 mu_mat = JinvT * y, mu = R0 * mu_mat;
  const Vec3 c = R0.transpose() * A, u = B.transpose() * c, beta = R0 * u;
  const Vec3 rxM = rot.cross(d.M_W);
  for (int i = 0; i < 3; ++i) {
    g[6 + i] = N[i] - d.n_W[i];
    g[i] = -g[6 + i];
    g[9 + i] = mu[i] + beta[i];
    g[3 + i] = A[i] - mu[i] - rxM[i] - beta[i];
  }
  const double e = d.h * EnergyDensity(d, s) - d.n_W.dot(dr) - d.M_W.dot(rot);

  // Z(-phi, mu_mat) (element_gradient.h, transposed): psi = -phi.
  const Vec3 psi = -phi, pu = psi.cross(mu_mat), w = zda * pu + zdg * psi.cross(pu);
  const Mat3 Z = -za * Hat(mu_mat) +
                 zg * (psi * mu_mat.transpose() + psi.dot(mu_mat) * Mat3::Identity() -
                       2 * mu_mat * psi.transpose()) +
                 w * psi.transpose();
  const Mat3 P = Jinv * R0.transpose();    // delta phi = [0, -P, P]
  const Mat3 W = R0 * B * R0.transpose();  // omega_e = [0, I - W, W]
  const Mat3 Q = Re.transpose() * Hat(dr) / d.h;
  const Mat3 RC = Re * d.C.asDiagonal();
  const Mat3 X = RC * Q - Hat(N);
  const Mat3 N_d = RC * Re.transpose() / d.h, N_1 = X * W, N_0 = X - N_1;  // delta N_W
  const Mat3 Hd = Hat(dr);
  const Mat3 A_d = -Hd * N_d + Hat(N), A_0 = -Hd * N_0, A_1 = -Hd * N_1;  // delta A
  const Mat3 Y = R0 * JinvT;
  const Mat3 mu_1 = Y * ((d.D / d.h).asDiagonal() * P + Z * P);  // delta mu (none along d)
  const Mat3 mu_0 = -Hat(mu) - mu_1 - Y * R0.transpose() * Hat(d.M_W);
  const Mat3 BT = B.transpose();
  const Mat3 V = 0.5 * Hat(c - u) * Th.transpose() * P;  // T(-phi/2) = T(phi/2)^T
  // R_0 B^T R_0^T = W^T, and R_0 B^T V is shared by the omega blocks.
  const Mat3 WT = W.transpose(), RBV = R0 * BT * V;
  const Mat3 beta_d = WT * A_d;
  const Mat3 beta_0 = -Hat(beta) + WT * (A_0 + Hat(A)) + RBV;
  const Mat3 beta_1 = WT * A_1 - RBV;
  const Mat3 RP = R0 * P, HM = Hat(d.M_W);
  const Mat3 rot_0 = -Hat(rot) - RP, rot_1 = RP;  // delta rot_W (none along d)

  // DG blocks: rows g_r0, g_w0, g_r1, g_w1; columns delta d, omega_0, omega_1. H's columns are
  // dr_0 (= -delta d), omega_0, dr_1 (= delta d), omega_1; the rotation diagonal blocks gain
  // 1/2 [G_omega]^ (the retraction's second order).
  const Mat3 G[4][3] = {
      {-N_d, -N_0, -N_1},
      {A_d - beta_d, A_0 - mu_0 + HM * rot_0 - beta_0, A_1 - mu_1 + HM * rot_1 - beta_1},
      {N_d, N_0, N_1},
      {beta_d, mu_0 + beta_0, mu_1 + beta_1}};
  Eigen::Matrix<double, K, K> Hm;
  for (int i = 0; i < 4; ++i) {
    Hm.block<3, 3>(3 * i, 0) = -G[i][0];
    Hm.block<3, 3>(3 * i, 3) = G[i][1];
    Hm.block<3, 3>(3 * i, 6) = G[i][0];
    Hm.block<3, 3>(3 * i, 9) = G[i][2];
  }
  Hm.block<3, 3>(3, 3) += 0.5 * Hat(Vec3(g[3], g[4], g[5]));
  Hm.block<3, 3>(9, 9) += 0.5 * Hat(Vec3(g[9], g[10], g[11]));
  for (int j = 0; j < K; ++j)
    for (int i = j; i < K; ++i) H[i * K + j] = H[j * K + i] = 0.5 * (Hm(i, j) + Hm(j, i));
  return e;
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
  for (const auto [slot, direction] : {std::pair{3, 3}, std::pair{9, 6}}) {  // J_l(xi)^T G(xi)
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
  if (d.kinematics == Kinematics::kMidpoint) return MidpointHessian(d, r0, q0, r1, q1, g, H);
  return ElementHessianAD(d, r0, q0, r1, q1, g, H);
}

}  // namespace jb
