// SPDX-License-Identifier: MIT
// The closed forms of models/element_hessian.h (its header gives the derivations), templated on
// the scalar S: element_hessian.cc instantiates them for double; the operation count
// (bench/micro/flop_count_benchmark.cc) runs them on a counting scalar. Each writes g[12] and
// either the Hessian H (symmetric) or, with `variation`, the first variation DG of the spatial
// gradient (ElementVariation), 12 x 12 row-major; each returns the element potential.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "models/element.h"
#include "models/element_gradient.h"

namespace jb::closed_form {

constexpr int K = 12;

template <typename S>
using M3 = Eigen::Matrix<S, 3, 3>;
template <typename S>
using V3 = Eigen::Matrix<S, 3, 1>;

template <typename S>
M3<S> Hat(const V3<S>& v) {
  M3<S> m;
  m << S(0), -v[2], v[1], v[2], S(0), -v[0], -v[1], v[0], S(0);
  return m;
}

// The rotation matrix of the quaternion w, x, y, z (normalised here, as ElementGradient does).
template <typename S>
M3<S> Rotation(const S* q_in) {
  S q[4];
  QuatNormalize(q_in, q);
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  M3<S> R;
  R << S(1) - S(2) * (y * y + z * z), S(2) * (x * y - w * z), S(2) * (x * z + w * y),
      S(2) * (x * y + w * z), S(1) - S(2) * (x * x + z * z), S(2) * (y * z - w * x),
      S(2) * (x * z - w * y), S(2) * (y * z + w * x), S(1) - S(2) * (x * x + y * y);
  return R;
}

template <typename S>
V3<S> Cast(const Vec3& v) {
  return V3<S>(S(v[0]), S(v[1]), S(v[2]));
}

// Z(psi, u) = d(J_l(psi) u)/d psi as a matrix (element_gradient.h gives Z^T s), from the
// coefficients of ZCoefficients at t^2 = |psi|^2.
template <typename S>
M3<S> ZMatrix(const V3<S>& psi, const V3<S>& u, S za, S zg, S zda, S zdg) {
  const V3<S> pu = psi.cross(u), w = zda * pu + zdg * psi.cross(pu);
  return -za * Hat(u) +
         zg * (psi * u.transpose() + psi.dot(u) * M3<S>::Identity() - S(2) * u * psi.transpose()) +
         w * psi.transpose();
}

// The second coefficients of Z's variation in psi: alpha''/t and gamma''/t, the derivatives of
// alpha'/t and gamma'/t (ZCoefficients) divided by t:
//   (t^2 cos t - 5 t sin t - 8 cos t + 8) / t^6,   (t^2 sin t + 7 t cos t + 8 t - 15 sin t) / t^7.
// Their closed forms lose about 8000 eps / t^7 relative to cancellation (1e-13 at t = 1.5), so
// below t^2 = 4 the series to t^22 (twelve terms in t^2; truncation below 1e-20 relative there;
// python3-sympy, series of the closed forms) replace them.
template <typename S>
void ZSecondCoefficients(const S& t2, S* ddalpha, S* ddgamma) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (t2 < S(4.0)) {
    static constexpr double a[12] = {1.0 / 90.0,
                                     -1.0 / 1680.0,
                                     1.0 / 75600.0,
                                     -1.0 / 5987520.0,
                                     1.0 / 726485760.0,
                                     -1.0 / 124540416000.0,
                                     1.0 / 28582025472000.0,
                                     -1.0 / 8447576417280000.0,
                                     1.0 / 3122224243826688000.0,
                                     -1.0 / 1410110003939180544000.0,
                                     1.0 / 763809585467056128000000.0,
                                     -1.0 / 488603116364926058496000000.0};
    static constexpr double c[12] = {1.0 / 630.0,
                                     -1.0 / 15120.0,
                                     1.0 / 831600.0,
                                     -1.0 / 77837760.0,
                                     1.0 / 10897286400.0,
                                     -1.0 / 2117187072000.0,
                                     1.0 / 543058483968000.0,
                                     -1.0 / 177399104762880000.0,
                                     1.0 / 71811157608013824000.0,
                                     -1.0 / 35252750098479513600000.0,
                                     1.0 / 20622858807610515456000000.0,
                                     -1.0 / 14169490374582855696384000000.0};
    *ddalpha = Horner(a, t2);
    *ddgamma = Horner(c, t2);
    return;
  }
  const S t = sqrt(t2), cs = cos(t), sn = sin(t), t6 = t2 * t2 * t2;
  *ddalpha = (t2 * cs - S(5) * t * sn - S(8) * cs + S(8)) / t6;
  *ddgamma = (t2 * sn + S(7) * t * cs + S(8) * t - S(15) * sn) / (t6 * t);
}

// DG (ElementVariation) from its blocks G (rows g_r0, g_w0, g_r1, g_w1; columns delta d,
// omega_0, omega_1): H's columns are dr_0 (= -delta d), omega_0, dr_1 (= delta d), omega_1.
// G[0] is not read: it is -G[2] (AssembleHessian).
template <typename S>
void WriteVariation(const M3<S> (&G)[4][3], S* DG) {
  for (int i = 0; i < 4; ++i) {
    const M3<S>(&Gi)[3] = G[i == 0 ? 2 : i];
    const S sign(i == 0 ? -1.0 : 1.0);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        S* row = DG + (3 * i + r) * K;
        row[c] = -(sign * Gi[0](r, c));
        row[3 + c] = sign * Gi[1](r, c);
        row[6 + c] = sign * Gi[0](r, c);
        row[9 + c] = sign * Gi[2](r, c);
      }
  }
}

// H = sym(DG), written block by block from G without DG; G[0] is not read. An interior element's
// rows satisfy g_r0 = -g_r1 (G[0] = -G[2], translation invariance), so H's r_0 rows and columns are
// exactly the negatives of its r_1 ones, and six 3 x 3 blocks give all sixteen. The retraction's
// 1/2 [G_omega]^ on the rotation diagonal blocks (element_hessian.h) is antisymmetric: its
// symmetric part is zero, so H leaves it out (adding it before the symmetrisation only added
// rounding).
template <typename S>
void AssembleHessian(const M3<S> (&G)[4][3], S* H) {
  using Mat = M3<S>;
  // H_IJ = B and H_JI = B^T, node blocks 0 r_0, 1 omega_0, 2 r_1, 3 omega_1.
  auto put = [H](int I, int J, const Mat& B) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        H[(3 * I + r) * K + 3 * J + c] = H[(3 * J + c) * K + 3 * I + r] = B(r, c);
  };
  // DG's block (I, J): G[I][0] for r_1 (delta d), -G[I][0] for r_0, G[I][1] for omega_0,
  // G[I][2] for omega_1; H_IJ = (DG_IJ + DG_JI^T) / 2.
  const Mat rr = S(0.5) * (G[2][0] + G[2][0].transpose());
  put(2, 2, rr);
  put(0, 0, rr);
  put(2, 0, -rr);
  const Mat w0r = S(0.5) * (G[1][0] + G[2][1].transpose());
  put(1, 2, w0r);
  put(1, 0, -w0r);
  const Mat w1r = S(0.5) * (G[3][0] + G[2][2].transpose());
  put(3, 2, w1r);
  put(3, 0, -w1r);
  put(1, 1, S(0.5) * (G[1][1] + G[1][1].transpose()));
  put(3, 1, S(0.5) * (G[3][1] + G[1][2].transpose()));
  put(3, 3, S(0.5) * (G[3][2] + G[3][2].transpose()));
}

// H (AssembleHessian) or, with `variation`, DG (WriteVariation), from the blocks G.
template <typename S>
void WriteOutput(const M3<S> (&G)[4][3], S* H, bool variation) {
  if (variation)
    WriteVariation(G, H);
  else
    AssembleHessian(G, H);
}

// The element's load data n_W and M_W (ElementData) in the scalar S: per lane when four
// elements are computed at once (models/lanes.h), whose other data must be the same.
template <typename S>
struct ElementLoads {
  V3<S> n_W, M_W;
};
template <typename S>
ElementLoads<S> LoadsOf(const ElementData& d) {
  static_assert(!kIsLanes<S>,
                "reads d.n_W and d.M_W: one element's loads, not per lane (models/lanes.h)");
  return {Cast<S>(d.n_W), Cast<S>(d.M_W)};
}

// What both closed forms read first: the strains, R_0, phi = h kappa, v, d = r_1 - r_0, t^2 =
// |phi|^2 and the element's data in the scalar S.
template <typename S>
struct ElementState {
  ElementState(const ElementData& d, const ElementLoads<S>& loads, const S* r0, const S* q0,
               const S* r1, const S* q1)
      : s(ComputeStrains(d.kinematics, d.h, r0, q0, r1, q1)),
        R0(Rotation(q0)),
        h(S(d.h)),
        phi(h * V3<S>(s.kappa[0], s.kappa[1], s.kappa[2])),
        v(s.v[0], s.v[1], s.v[2]),
        dr(V3<S>(r1[0], r1[1], r1[2]) - V3<S>(r0[0], r0[1], r0[2])),
        C(Cast<S>(d.C)),
        D(Cast<S>(d.D)),
        M_W(loads.M_W),
        n_W(loads.n_W),
        t2(phi.squaredNorm()) {}
  ElementStrains<S> s;
  M3<S> R0;
  S h;
  V3<S> phi, v, dr, C, D, M_W, n_W;
  S t2;
};

// The midpoint closed form (element_hessian.h), block by block: a 3 x 9 variation X is kept as
// its three 3 x 3 blocks (delta d, omega_0, omega_1), so the selections S_0, S_w cost nothing.
template <typename S>
S MidpointHessian(const ElementData& d, const ElementLoads<S>& loads, const S* r0, const S* q0,
                  const S* r1, const S* q1, S* g, S* H, bool variation) {
  using Mat = M3<S>;
  using Vec = V3<S>;
  const ElementState<S> st(d, loads, r0, q0, r1, q1);
  const ElementStrains<S>& s = st.s;
  const Mat &R0 = st.R0, Re = Rotation(s.q_e);
  const S h = st.h, t2 = st.t2;
  const Vec &phi = st.phi, &v = st.v, &dr = st.dr, &C = st.C, &D = st.D, &M_W = st.M_W,
            &n_W = st.n_W;
  // J^-1 = I - phi^/2 + b phi^2; T(phi/2) = I + a_h phi^/2 + g_h phi^2/4; Z's coefficients.
  const S b = InverseTCoefficient(t2);
  S a_h, g_h, za, zg, zda, zdg;
  TCoefficients(S(0.25) * t2, &a_h, &g_h);
  ZCoefficients(t2, &za, &zg, &zda, &zdg);
  const Mat P1 = Hat(phi), P2 = P1 * P1;
  const Mat Jinv = Mat::Identity() - S(0.5) * P1 + b * P2;
  const Mat JinvT = Jinv.transpose();
  const Mat Th = Mat::Identity() + S(0.5) * a_h * P1 + S(0.25) * g_h * P2;  // T(phi/2)
  const Mat B = S(0.5) * Th * Jinv;                                         // (I + exp(phi^/2))^-1

  const Vec sigma = C.cwiseProduct(v - Vec::UnitZ());
  const Vec m = D.cwiseProduct(phi / h - Cast<S>(d.u0));
  const Vec N = Re * sigma, A = N.cross(dr), rot = R0 * phi;
  const Vec y = m - R0.transpose() * M_W;
  const Vec mu_mat = JinvT * y, mu = R0 * mu_mat;
  const Vec c = R0.transpose() * A, u = B.transpose() * c, beta = R0 * u;
  const Vec rxM = rot.cross(M_W);
  for (int i = 0; i < 3; ++i) {
    g[6 + i] = N[i] - n_W[i];
    g[i] = -g[6 + i];
    g[9 + i] = mu[i] + beta[i];
    g[3 + i] = A[i] - mu[i] - rxM[i] - beta[i];
  }
  const S e = h * EnergyDensity(d, s) - n_W.dot(dr) - M_W.dot(rot);

  const Mat Z = ZMatrix<S>(-phi, mu_mat, za, zg, zda, zdg);  // Z(-phi, mu_mat)
  const Mat P = Jinv * R0.transpose();                       // delta phi = [0, -P, P]
  const Mat W = R0 * B * R0.transpose();                     // omega_e = [0, I - W, W]
  const Mat Q = Re.transpose() * Hat(dr) / h;
  const Mat RC = Re * C.asDiagonal();
  const Mat X = RC * Q - Hat(N);
  // G's blocks (WriteOutput): rows g_r0 (not computed: -G[2]), g_w0, g_r1, g_w1; columns
  // delta d, omega_0, omega_1. The blocks that are also intermediate results are computed in
  // place (copies of 3 x 3 matrices of lanes were a tenth of the four-lane kernel's time).
  Mat G[4][3];
  Mat &N_d = G[2][0], &N_0 = G[2][1], &N_1 = G[2][2];  // delta N_W
  N_d = RC * Re.transpose() / h;
  N_1 = X * W;
  N_0 = X - N_1;
  const Mat Hd = Hat(dr);
  const Mat A_d = -Hd * N_d + Hat(N), A_0 = -Hd * N_0, A_1 = -Hd * N_1;  // delta A
  const Mat Y = R0 * JinvT;
  const Vec Dh = D / h;
  const Mat mu_1 = Y * (Dh.asDiagonal() * P + Z * P);  // delta mu (none along d)
  const Mat mu_0 = -Hat(mu) - mu_1 - Y * R0.transpose() * Hat(M_W);
  const Mat BT = B.transpose();
  const Mat V = S(0.5) * Hat<S>(c - u) * Th.transpose() * P;  // T(-phi/2) = T(phi/2)^T
  // R_0 B^T R_0^T = W^T, and R_0 B^T V is shared by the omega blocks.
  const Mat WT = W.transpose(), RBV = R0 * BT * V;
  Mat& beta_d = G[3][0];
  beta_d = WT * A_d;
  const Mat beta_0 = -Hat(beta) + WT * (A_0 + Hat(A)) + RBV;
  const Mat beta_1 = WT * A_1 - RBV;
  const Mat RP = R0 * P, HM = Hat(M_W);
  const Mat rot_0 = -Hat(rot) - RP, rot_1 = RP;  // delta rot_W (none along d)

  G[1][0] = A_d - beta_d;
  G[1][1] = A_0 - mu_0 + HM * rot_0 - beta_0;
  G[1][2] = A_1 - mu_1 + HM * rot_1 - beta_1;
  G[3][1] = mu_0 + beta_0;
  G[3][2] = mu_1 + beta_1;
  WriteOutput(G, H, variation);
  return e;
}

// The helicoidal closed form (element_hessian.h), block by block (as MidpointHessian).
template <typename S>
S HelicoidalHessian(const ElementData& d, const ElementLoads<S>& loads, const S* r0, const S* q0,
                    const S* r1, const S* q1, S* g, S* H, bool variation) {
  using Mat = M3<S>;
  using Vec = V3<S>;
  const ElementState<S> st(d, loads, r0, q0, r1, q1);
  const ElementStrains<S>& s = st.s;
  const Mat &R0 = st.R0, R0T = R0.transpose();
  const S h = st.h, t2 = st.t2;
  const Vec &phi = st.phi, &v = st.v, &dr = st.dr, &C = st.C, &D = st.D, &M_W = st.M_W,
            &n_W = st.n_W;
  const S b = InverseTCoefficient(t2);
  S za, zg, zda, zdg, zdda, zddg;
  ZCoefficients(t2, &za, &zg, &zda, &zdg);
  ZSecondCoefficients(t2, &zdda, &zddg);
  const Mat P1 = Hat(phi), P2 = P1 * P1;
  const Mat Jinv = Mat::Identity() - S(0.5) * P1 + b * P2, JinvT = Jinv.transpose();

  // The gradient (element_gradient.h, helicoidal).
  const Vec sigma = C.cwiseProduct(v - Vec::UnitZ());
  const Vec s_mat = JinvT * sigma, N = R0 * s_mat, A = N.cross(dr), rot = R0 * phi;
  const Mat Zv = ZMatrix(phi, v, za, zg, zda, zdg);  // Z(phi, v)
  const Vec zs = Zv.transpose() * s_mat;
  const Vec m = D.cwiseProduct(phi / h - Cast<S>(d.u0));
  const Vec m_eff = m - R0T * M_W - h * zs;
  const Vec mu_mat = JinvT * m_eff, mu = R0 * mu_mat;
  const Vec rxM = rot.cross(M_W);
  for (int i = 0; i < 3; ++i) {
    g[6 + i] = N[i] - n_W[i];
    g[i] = -g[6 + i];
    g[9 + i] = mu[i];
    g[3 + i] = A[i] - mu[i] - rxM[i];
  }
  const S e = h * EnergyDensity(d, s) - n_W.dot(dr) - M_W.dot(rot);

  // Hf: the Hessian in phi of f = s_mat . J_l(phi) v (so grad f = zs).
  const Vec vxs = v.cross(s_mat), pxv = phi.cross(v);
  const S ps = phi.dot(s_mat), pv = phi.dot(v), vs = v.dot(s_mat);
  const S f1 = pxv.dot(s_mat), f2 = pv * ps - t2 * vs;    // (phi x v).s, (phi x (phi x v)).s
  const Vec lin = ps * v + pv * s_mat - S(2) * vs * phi;  // grad of f2
  const S k = zda * f1 + zdg * f2;
  const Vec c1 = zda * vxs + zdg * lin;
  const Vec grad_k = (zdda * f1 + zddg * f2) * phi + c1;
  const Mat Hf =
      c1 * phi.transpose() + phi * grad_k.transpose() +
      zg * (v * s_mat.transpose() + s_mat * v.transpose() - S(2) * vs * Mat::Identity()) +
      k * Mat::Identity();

  const Mat P = Jinv * R0T;  // delta phi = [0, -P, P]
  const Mat Hd = Hat(dr), HM = Hat(M_W);
  // delta v = J^-1 (delta b - Zv delta phi), delta b = [R0^T, R0^T d^, 0] / h.
  const Mat JZP = Jinv * Zv * P;
  const Mat v_d = P / h, v_1 = -JZP, v_0 = P * Hd / h + JZP;
  // delta s_mat = J^-T (C delta v + Zs delta phi), Zs = Z(-phi, s_mat).
  const Mat Zs = ZMatrix<S>(-phi, s_mat, za, zg, zda, zdg);
  const Mat ZsP = Zs * P, JTC = JinvT * C.asDiagonal();
  const Mat sm_d = JTC * v_d, sm_1 = JTC * v_1 + JinvT * ZsP, sm_0 = JTC * v_0 - JinvT * ZsP;
  Mat G[4][3];  // as MidpointHessian's: G[0] not computed, intermediate blocks in place
  Mat &N_d = G[2][0], &N_0 = G[2][1], &N_1 = G[2][2];  // delta N_W
  N_d = R0 * sm_d;
  N_1 = R0 * sm_1;
  N_0 = R0 * sm_0 - Hat(N);
  const Mat A_d = -Hd * N_d + Hat(N), A_0 = -Hd * N_0, A_1 = -Hd * N_1;  // delta A
  // delta zs = Zv^T delta s_mat - Zs^T delta v + Hf delta phi;
  // delta mu_mat = J^-T (delta m_eff + Zm delta phi), Zm = Z(-phi, mu_mat).
  const Mat ZvT = Zv.transpose(), ZsT = Zs.transpose();
  const Mat Zm = ZMatrix<S>(-phi, mu_mat, za, zg, zda, zdg);
  const Vec Dh = D / h;
  const Mat KP = Dh.asDiagonal() * P - h * (Hf * P) + Zm * P;  // along delta phi
  const Mat E_d = -h * (ZvT * sm_d - ZsT * v_d);
  const Mat E_1 = KP - h * (ZvT * sm_1 - ZsT * v_1);
  const Mat E_0 = -KP - R0T * HM - h * (ZvT * sm_0 - ZsT * v_0);
  const Mat Y = R0 * JinvT;
  Mat &mu_d = G[3][0], &mu_0 = G[3][1], &mu_1 = G[3][2];  // delta mu
  mu_d = Y * E_d;
  mu_1 = Y * E_1;
  mu_0 = Y * E_0 - Hat(mu);
  const Mat RP = R0 * P;
  const Mat rot_0 = -Hat(rot) - RP, rot_1 = RP;  // delta rot_W (none along d)
  G[1][0] = A_d - mu_d;
  G[1][1] = A_0 - mu_0 + HM * rot_0;
  G[1][2] = A_1 - mu_1 + HM * rot_1;
  WriteOutput(G, H, variation);
  return e;
}

// The same with the element's own loads.
template <typename S>
S MidpointHessian(const ElementData& d, const S* r0, const S* q0, const S* r1, const S* q1, S* g,
                  S* H, bool variation) {
  return MidpointHessian(d, LoadsOf<S>(d), r0, q0, r1, q1, g, H, variation);
}
template <typename S>
S HelicoidalHessian(const ElementData& d, const S* r0, const S* q0, const S* r1, const S* q1, S* g,
                    S* H, bool variation) {
  return HelicoidalHessian(d, LoadsOf<S>(d), r0, q0, r1, q1, g, H, variation);
}

}  // namespace jb::closed_form
