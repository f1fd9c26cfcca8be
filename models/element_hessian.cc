// SPDX-License-Identifier: MIT
#include "models/element_hessian.h"

#include <ceres/jet.h>

#include <cmath>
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

// Z(psi, u) = d(J_l(psi) u)/d psi as a matrix (element_gradient.h gives Z^T s), from the
// coefficients of ZCoefficients at t^2 = |psi|^2.
Mat3 ZMatrix(const Vec3& psi, const Vec3& u, double za, double zg, double zda, double zdg) {
  const Vec3 pu = psi.cross(u), w = zda * pu + zdg * psi.cross(pu);
  return -za * Hat(u) +
         zg * (psi * u.transpose() + psi.dot(u) * Mat3::Identity() - 2 * u * psi.transpose()) +
         w * psi.transpose();
}

// DG itself (ElementVariation): 12 x 12 row-major, columns dr_0, omega_0, dr_1, omega_1.
void WriteVariation(const Mat3 (&G)[4][3], double* DG) {
  Eigen::Map<Eigen::Matrix<double, K, K, Eigen::RowMajor>> D(DG);
  for (int i = 0; i < 4; ++i) {
    D.block<3, 3>(3 * i, 0) = -G[i][0];
    D.block<3, 3>(3 * i, 3) = G[i][1];
    D.block<3, 3>(3 * i, 6) = G[i][0];
    D.block<3, 3>(3 * i, 9) = G[i][2];
  }
}

// H from the first variation DG of the spatial tangent gradient (blocks: rows g_r0, g_w0, g_r1,
// g_w1; columns delta d, omega_0, omega_1). H's columns are dr_0 (= -delta d), omega_0, dr_1
// (= delta d), omega_1; the rotation diagonal blocks gain 1/2 [G_omega]^ (the retraction's second
// order); H is symmetrised.
void AssembleHessian(const Mat3 (&G)[4][3], const double* g, double* H) {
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
}

// The midpoint closed form of the header, block by block: a 3 x 9 variation X is kept as its
// three 3 x 3 blocks (delta d, omega_0, omega_1), so the selections S_0, S_w cost nothing.
// flatten: every Eigen product and helper inlined into one body (GCC otherwise keeps about 30
// small out-of-line loops; ElementStiffness/midpoint, bench/micro/stiffness_benchmark.cc).
// variation: write DG (ElementVariation) instead of the Hessian.
[[gnu::flatten]] double MidpointHessian(const ElementData& d, const double* r0, const double* q0,
                                        const double* r1, const double* q1, double* g, double* H,
                                        bool variation) {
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
  const Mat3 Z = ZMatrix(-phi, mu_mat, za, zg, zda, zdg);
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

  const Mat3 G[4][3] = {
      {-N_d, -N_0, -N_1},
      {A_d - beta_d, A_0 - mu_0 + HM * rot_0 - beta_0, A_1 - mu_1 + HM * rot_1 - beta_1},
      {N_d, N_0, N_1},
      {beta_d, mu_0 + beta_0, mu_1 + beta_1}};
  if (variation)
    WriteVariation(G, H);
  else
    AssembleHessian(G, g, H);
  return e;
}

// The second coefficients of Z's variation in psi: alpha''/t and gamma''/t, the derivatives of
// alpha'/t and gamma'/t (ZCoefficients) divided by t:
//   (t^2 cos t - 5 t sin t - 8 cos t + 8) / t^6,   (t^2 sin t + 7 t cos t + 8 t - 15 sin t) / t^7.
// Their closed forms lose about 700 eps / t^6 relative, so below t^2 = 2.25 the series (to t^16,
// truncation below 1e-16 relative there; python3-sympy, series of the closed forms) replace them.
void ZSecondCoefficients(double t2, double* ddalpha, double* ddgamma) {
  if (t2 < 2.25) {
    static constexpr double a[9] = {1.0 / 90,
                                    -1.0 / 1680,
                                    1.0 / 75600,
                                    -1.0 / 5987520,
                                    1.0 / 726485760,
                                    -1.0 / 124540416000,
                                    1.0 / 28582025472000,
                                    -1.0 / 8447576417280000,
                                    1.0 / 3122224243826688000.0};
    static constexpr double c[9] = {1.0 / 630,
                                    -1.0 / 15120,
                                    1.0 / 831600,
                                    -1.0 / 77837760,
                                    1.0 / 10897286400,
                                    -1.0 / 2117187072000,
                                    1.0 / 543058483968000,
                                    -1.0 / 177399104762880000.0,
                                    1.0 / 71811157608013824000.0};
    double pa = a[8], pc = c[8];
    for (int k = 7; k >= 0; --k) pa = pa * t2 + a[k], pc = pc * t2 + c[k];
    *ddalpha = pa, *ddgamma = pc;
    return;
  }
  const double t = std::sqrt(t2), cs = std::cos(t), sn = std::sin(t), t6 = t2 * t2 * t2;
  *ddalpha = (t2 * cs - 5 * t * sn - 8 * cs + 8) / t6;
  *ddgamma = (t2 * sn + 7 * t * cs + 8 * t - 15 * sn) / (t6 * t);
}

// The helicoidal closed form of the header, block by block (as MidpointHessian).
[[gnu::flatten]] double HelicoidalHessian(const ElementData& d, const double* r0, const double* q0,
                                          const double* r1, const double* q1, double* g, double* H,
                                          bool variation) {
  const ElementStrains<double> s = ComputeStrains(d.kinematics, d.h, r0, q0, r1, q1);
  const Mat3 R0 = Rotation(q0), R0T = R0.transpose();
  const Vec3 phi = d.h * Vec3(s.kappa[0], s.kappa[1], s.kappa[2]);
  const Vec3 v(s.v[0], s.v[1], s.v[2]);
  const Vec3 dr = Vec3(r1[0], r1[1], r1[2]) - Vec3(r0[0], r0[1], r0[2]);
  const double t2 = phi.squaredNorm();
  const double b = InverseTCoefficient(t2);
  double za, zg, zda, zdg, zdda, zddg;
  ZCoefficients(t2, &za, &zg, &zda, &zdg);
  ZSecondCoefficients(t2, &zdda, &zddg);
  const Mat3 P1 = Hat(phi), P2 = P1 * P1;
  const Mat3 Jinv = Mat3::Identity() - 0.5 * P1 + b * P2, JinvT = Jinv.transpose();

  // The gradient (element_gradient.h, helicoidal).
  const Vec3 sigma = d.C.cwiseProduct(v - Vec3::UnitZ());
  const Vec3 s_mat = JinvT * sigma, N = R0 * s_mat, A = N.cross(dr), rot = R0 * phi;
  const Mat3 Zv = ZMatrix(phi, v, za, zg, zda, zdg);  // Z(phi, v)
  const Vec3 zs = Zv.transpose() * s_mat;
  const Vec3 m = d.D.cwiseProduct(phi / d.h - d.u0);
  const Vec3 m_eff = m - R0T * d.M_W - d.h * zs;
  const Vec3 mu_mat = JinvT * m_eff, mu = R0 * mu_mat;
  const Vec3 rxM = rot.cross(d.M_W);
  for (int i = 0; i < 3; ++i) {
    g[6 + i] = N[i] - d.n_W[i];
    g[i] = -g[6 + i];
    g[9 + i] = mu[i];
    g[3 + i] = A[i] - mu[i] - rxM[i];
  }
  const double e = d.h * EnergyDensity(d, s) - d.n_W.dot(dr) - d.M_W.dot(rot);

  // Hf: the Hessian in phi of f = s_mat . J_l(phi) v (so grad f = zs).
  const Vec3 vxs = v.cross(s_mat), pxv = phi.cross(v);
  const double ps = phi.dot(s_mat), pv = phi.dot(v), vs = v.dot(s_mat);
  const double f1 = pxv.dot(s_mat), f2 = pv * ps - t2 * vs;  // (phi x v).s, (phi x (phi x v)).s
  const Vec3 lin = ps * v + pv * s_mat - 2 * vs * phi;       // grad of f2
  const double k = zda * f1 + zdg * f2;
  const Vec3 grad_k = (zdda * f1 + zddg * f2) * phi + zda * vxs + zdg * lin;
  const Vec3 c1 = zda * vxs + zdg * lin;
  const Mat3 Hf = c1 * phi.transpose() + phi * grad_k.transpose() +
                  zg * (v * s_mat.transpose() + s_mat * v.transpose() - 2 * vs * Mat3::Identity()) +
                  k * Mat3::Identity();

  const Mat3 P = Jinv * R0T;  // delta phi = [0, -P, P]
  const Mat3 Hd = Hat(dr), HM = Hat(d.M_W);
  // delta v = J^-1 (delta b - Zv delta phi), delta b = [R0^T, R0^T d^, 0] / h.
  const Mat3 JZP = Jinv * Zv * P;
  const Mat3 v_d = P / d.h, v_1 = -JZP, v_0 = P * Hd / d.h + JZP;
  // delta s_mat = J^-T (C delta v + Zs delta phi), Zs = Z(-phi, s_mat).
  const Mat3 Zs = ZMatrix(-phi, s_mat, za, zg, zda, zdg);
  const Mat3 ZsP = Zs * P, JTC = JinvT * d.C.asDiagonal();
  const Mat3 sm_d = JTC * v_d, sm_1 = JTC * v_1 + JinvT * ZsP, sm_0 = JTC * v_0 - JinvT * ZsP;
  const Mat3 N_d = R0 * sm_d, N_1 = R0 * sm_1, N_0 = R0 * sm_0 - Hat(N);  // delta N_W
  const Mat3 A_d = -Hd * N_d + Hat(N), A_0 = -Hd * N_0, A_1 = -Hd * N_1;  // delta A
  // delta zs = Zv^T delta s_mat - Zs^T delta v + Hf delta phi;
  // delta mu_mat = J^-T (delta m_eff + Zm delta phi), Zm = Z(-phi, mu_mat).
  const Mat3 ZvT = Zv.transpose(), ZsT = Zs.transpose();
  const Mat3 Zm = ZMatrix(-phi, mu_mat, za, zg, zda, zdg);
  const Mat3 KP = (d.D / d.h).asDiagonal() * P - d.h * (Hf * P) + Zm * P;  // along delta phi
  const Mat3 E_d = -d.h * (ZvT * sm_d - ZsT * v_d);
  const Mat3 E_1 = KP - d.h * (ZvT * sm_1 - ZsT * v_1);
  const Mat3 E_0 = -KP - R0T * HM - d.h * (ZvT * sm_0 - ZsT * v_0);
  const Mat3 Y = R0 * JinvT;
  const Mat3 mu_d = Y * E_d, mu_1 = Y * E_1, mu_0 = Y * E_0 - Hat(mu);  // delta mu
  const Mat3 RP = R0 * P;
  const Mat3 rot_0 = -Hat(rot) - RP, rot_1 = RP;  // delta rot_W (none along d)
  const Mat3 G[4][3] = {{-N_d, -N_0, -N_1},
                        {A_d - mu_d, A_0 - mu_0 + HM * rot_0, A_1 - mu_1 + HM * rot_1},
                        {N_d, N_0, N_1},
                        {mu_d, mu_0, mu_1}};
  if (variation)
    WriteVariation(G, H);
  else
    AssembleHessian(G, g, H);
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
  if (d.kinematics == Kinematics::kMidpoint) return MidpointHessian(d, r0, q0, r1, q1, g, H, false);
  return HelicoidalHessian(d, r0, q0, r1, q1, g, H, false);
}

double ElementVariation(const ElementData& d, const double* r0, const double* q0, const double* r1,
                        const double* q1, double* g, double* DG) {
  if (d.kinematics == Kinematics::kMidpoint) return MidpointHessian(d, r0, q0, r1, q1, g, DG, true);
  return HelicoidalHessian(d, r0, q0, r1, q1, g, DG, true);
}

}  // namespace jb
