// SPDX-License-Identifier: MIT
#include "bench/verify/manufactured.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bench/harness/build_info.h"
#include "models/joints/joint_model.h"
#include "models/load_lumping.h"
#include "models/quadrature.h"
#include "models/rotation.h"
#include "models/scene/scene_error.h"
#include "solvers/analyses/extrapolation.h"

namespace jb {
namespace {

// A polynomial in t = s / l, coefficients of t^0, t^1, ...
struct Poly {
  std::vector<double> c;
  double operator()(double t) const {
    double v = 0;
    for (size_t i = c.size(); i-- > 0;) v = v * t + c[i];
    return v;
  }
  Poly Derivative() const {  // d/dt
    Poly d;
    for (size_t i = 1; i < c.size(); ++i) d.c.push_back(i * c[i]);
    return d;
  }
};
Poly operator+(const Poly& a, const Poly& b) {
  Poly r;
  r.c.assign(std::max(a.c.size(), b.c.size()), 0.0);
  for (size_t i = 0; i < a.c.size(); ++i) r.c[i] += a.c[i];
  for (size_t i = 0; i < b.c.size(); ++i) r.c[i] += b.c[i];
  return r;
}
Poly operator*(const Poly& a, const Poly& b) {
  Poly r;
  if (a.c.empty() || b.c.empty()) return r;
  r.c.assign(a.c.size() + b.c.size() - 1, 0.0);
  for (size_t i = 0; i < a.c.size(); ++i)
    for (size_t j = 0; j < b.c.size(); ++j) r.c[i + j] += a.c[i] * b.c[j];
  return r;
}
Poly operator*(double k, const Poly& a) {
  Poly r = a;
  for (double& v : r.c) v *= k;
  return r;
}
Poly Constant(double v) { return Poly{{v}}; }
// int_t^1 p(tau) dtau, as a polynomial in t.
Poly IntegralToOne(const Poly& p) {
  Poly P;  // antiderivative, P(0) = 0
  P.c.push_back(0);
  for (size_t i = 0; i < p.c.size(); ++i) P.c.push_back(p.c[i] / (i + 1));
  return Constant(P(1.0)) + (-1.0) * P;
}

// One beam's manufactured statics (header), in t = s / l.
struct BeamField {
  double l = 1;
  Vec3 C, D, u0;
  double a = 0;               // 1/GA - 1/EA
  Poly K[3], dK[3], N3, dN3;  // dK, dN3: d/ds
  Poly b1, b2, db1, db2;      // b = -(M' + K x M), components 1 and 2, and d/ds

  void Finish() {
    for (int i = 0; i < 3; ++i) dK[i] = (1.0 / l) * K[i].Derivative();
    dN3 = (1.0 / l) * N3.Derivative();
    Poly M[3], dM[3];
    for (int i = 0; i < 3; ++i) {
      M[i] = D[i] * (K[i] + Constant(-u0[i]));
      dM[i] = D[i] * dK[i];
    }
    // (K x M)_1 = K2 M3 - K3 M2, (K x M)_2 = K3 M1 - K1 M3.
    b1 = (-1.0) * (dM[0] + K[1] * M[2] + (-1.0) * (K[2] * M[1]));
    b2 = (-1.0) * (dM[1] + K[2] * M[0] + (-1.0) * (K[0] * M[2]));
    db1 = (1.0 / l) * b1.Derivative();
    db2 = (1.0 / l) * b2.Derivative();
  }
  Vec3 Curvature(double s) const { return {K[0](s / l), K[1](s / l), K[2](s / l)}; }
  Vec3 Moment(double s) const { return D.cwiseProduct(Curvature(s) - u0); }
  // N and dN/ds at s.
  void Force(double s, Vec3* N, Vec3* dN) const {
    const double t = s / l, n3 = N3(t), dn3 = dN3(t);
    const double d1 = 1 - n3 * a, d2 = n3 * a - 1;
    (*N) << b2(t) / d1, b1(t) / d2, n3;
    (*dN) << (db2(t) * d1 + b2(t) * a * dn3) / (d1 * d1),
        (db1(t) * d2 - b1(t) * a * dn3) / (d2 * d2), dn3;
  }
  // The density f = -(N' + K x N) in the directors.
  Vec3 Density(double s) const {
    Vec3 N, dN;
    Force(s, &N, &dN);
    return -(dN + Curvature(s).cross(N));
  }
};

// The shape of one beam's field beyond its end conditions at s = l: K_i gains
// (t - 1)^2 (A_i + B_i t) (i = 1, 2) and N3 gains alpha (t - 1)(1 + c t).
struct Shape {
  double A[2], B[2], alpha;
};

// The end conditions at s = l fix K(l) and, through N(l), the slopes K1'(l), K2'(l); the shape
// terms make the field non-trivial (BuildField).
BeamField BuildField(const BeamSpec& spec, const Vec3& K_end, const Vec3& N_end, int index,
                     const Shape& shape) {
  BeamField f;
  const Section& sec = spec.section;
  f.l = spec.length;
  f.C = sec.C();
  f.D = sec.D();
  f.u0 = sec.curvature0;
  f.a = 1 / sec.GA1 - 1 / sec.EA;
  const Vec3 M_end = f.D.cwiseProduct(K_end - f.u0);
  const Vec3 KxM = K_end.cross(M_end);
  // b(l) from N(l): b1 = N2 (N3 a - 1), b2 = N1 (1 - N3 a); M'(l) = -b(l) - (K x M)(l).
  const double b1 = N_end[1] * (N_end[2] * f.a - 1), b2 = N_end[0] * (1 - N_end[2] * f.a);
  const double slope[2] = {(-b1 - KxM[0]) / f.D[0], (-b2 - KxM[1]) / f.D[1]};
  const Poly u{{-1, 1}};  // t - 1
  for (int i = 0; i < 2; ++i)
    f.K[i] = Constant(K_end[i]) + (slope[i] * f.l) * u + (u * u * Poly{{shape.A[i], shape.B[i]}});
  f.N3 = Constant(N_end[2]) + shape.alpha * (u * Poly{{1, 0.5 - 0.2 * index}});
  // GJ K3' = -(K x M)_3 = -(K1 M2 - K2 M1), M_i = D_i (K_i - u0_i): K3(t) = K3(1) - l int_t^1.
  const Poly M1 = f.D[0] * (f.K[0] + Constant(-f.u0[0])),
             M2 = f.D[1] * (f.K[1] + Constant(-f.u0[1]));
  const Poly dK3 = (-1.0 / f.D[2]) * (f.K[0] * M2 + (-1.0) * (f.K[1] * M1));  // d/ds
  f.K[2] = Constant(K_end[2]) + (-f.l) * IntegralToOne(dK3);
  f.Finish();
  // The shear forces divide by 1 - N3 a: keep the tension well below GA (else the amplitude is
  // reduced, Verify).
  for (int k = 0; k <= 16; ++k)
    if (std::abs(f.N3(k / 16.0) * f.a) > 0.5)
      throw InputError(spec.id, spec.line, "section",
                       "verify: the manufactured tension reaches half the shear stiffness");
  return f;
}

// The beam's field: shape terms A_i = (0.8, -0.6) amp / l, B_i = A_i c_i, and a tension growing
// towards the base, alpha = -0.5 amp EI / l^2 (a compressed manufactured state could buckle, and
// the solvers would find another equilibrium). With start_scale < 1 the wrench at the start,
// the bending moment D_i (K_i(0) - u0_i) and the force N(0), is that fraction of this field's
// (the shear forces about so: they divide by 1 - N3 a): the child of a soft joint, whose
// coordinates are the transmitted wrench over the joint's stiffness. A_i sets K_i(0), B_i then
// K_i'(0) and so, through b(0) = -(M' + K x M)(0), the shear forces, and alpha N3(0); K3(0)
// enters b(0), and the torsion integral ties it to the whole field, so B is iterated. The
// torsion M3(0) is not scaled: GJ K3' = -(K x M)_3 fixes it from K3(l), the chain downstream.
// free_axis (0 or 1; -1 none): the start's bending moment about that director is zero (a
// pivot support turns freely about it).
BeamField DesignBeam(const BeamSpec& spec, const Vec3& K_end, const Vec3& N_end, double amp,
                     int index, double start_scale, int free_axis = -1) {
  const double l = spec.length;
  const double c[2] = {0.7 - 0.3 * index, -0.4 + 0.2 * index};
  const double EI = std::max(spec.section.EI1, spec.section.EI2);
  Shape shape{{0.8 * amp / l, -0.6 * amp / l}, {0, 0}, -0.5 * amp * EI / (l * l)};
  for (int i = 0; i < 2; ++i) shape.B[i] = shape.A[i] * c[i];
  BeamField f = BuildField(spec, K_end, N_end, index, shape);
  if (free_axis >= 0) {
    shape.A[free_axis] -= f.Curvature(0)[free_axis] - f.u0[free_axis];
    f = BuildField(spec, K_end, N_end, index, shape);
  }
  if (start_scale == 1) return f;
  const Vec3 K0 = f.Curvature(0);
  const double b0[2] = {f.b1(0), f.b2(0)};
  const double N3_0 = f.N3(0);
  // K_i(0) = K_i(l) - l K_i'(l) + A_i: moved towards u0_i.
  for (int i = 0; i < 2; ++i) shape.A[i] += (start_scale - 1) * (K0[i] - f.u0[i]);
  shape.alpha = N_end[2] - start_scale * N3_0;  // N3(0) = N3(l) - alpha
  for (int pass = 0; pass < 20; ++pass) {
    f = BuildField(spec, K_end, N_end, index, shape);
    // M'(0) = -b(0) - (K x M)(0) with b(0) the scaled one; l dK_i/ds(0) = l K_i'(l) - 2 A_i + B_i.
    const Vec3 K = f.Curvature(0), KxM = K.cross(f.Moment(0));
    double change = 0;
    for (int i = 0; i < 2; ++i) {
      const double target = (-start_scale * b0[i] - KxM[i]) / f.D[i];
      const double delta = (target - f.dK[i](0)) * l;
      shape.B[i] += delta;
      change = std::max(change, std::abs(delta) / (std::abs(shape.B[i]) + amp / l + 1e-300));
    }
    if (change <= 1e-15) break;
  }
  return BuildField(spec, K_end, N_end, index, shape);
}

// The kinematics of one beam: r' = R (e3 + C^-1 N), q' = q (0, K) / 2.
struct OdeData {
  const BeamField* field;
};
int Rhs(double s, const double y[], double dydt[], void* params) {
  const BeamField& f = *static_cast<OdeData*>(params)->field;
  Vec3 N, dN;
  f.Force(s, &N, &dN);
  const Vec3 K = f.Curvature(s);
  const double v[3] = {N[0] / f.C[0], N[1] / f.C[1], 1 + N[2] / f.C[2]};
  double q[4] = {y[3], y[4], y[5], y[6]};
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& qi : q) qi /= norm;
  QuatRotate(q, v, dydt);
  const double w[4] = {0, 0.5 * K[0], 0.5 * K[1], 0.5 * K[2]};
  QuatMul(q, w, dydt + 3);
  return GSL_SUCCESS;
}

// Frames at the sorted positions `s` of one beam from the start frame (r0, q0).
std::vector<NodeFrame> Integrate(const BeamField& f, const NodeFrame& start,
                                 const std::vector<double>& s) {
  OdeData data{&f};
  gsl_odeiv2_system sys{Rhs, nullptr, 7, &data};
  gsl_odeiv2_driver* d =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * f.l, 1e-13, 1e-13);
  double y[7] = {start.r_W[0], start.r_W[1], start.r_W[2], start.q.w(),
                 start.q.x(),  start.q.y(),  start.q.z()};
  double at = 0;
  std::vector<NodeFrame> out;
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  for (double target : s) {
    if (target > at && gsl_odeiv2_driver_apply(d, &at, target, y) != GSL_SUCCESS) {
      gsl_set_error_handler(previous);
      gsl_odeiv2_driver_free(d);
      throw std::runtime_error("verify: the manufactured kinematics could not be integrated");
    }
    NodeFrame fr;
    fr.r_W = Vec3(y[0], y[1], y[2]);
    fr.q = Quat(y[3], y[4], y[5], y[6]).normalized();
    out.push_back(fr);
  }
  gsl_set_error_handler(previous);
  gsl_odeiv2_driver_free(d);
  return out;
}

// Ambient coordinates of a joint from tangent parameters (scalars as they are, a rotation block
// as exp(theta)).
std::vector<double> Ambient(const JointModel& joint, const std::vector<double>& xi) {
  std::vector<double> c;
  for (int i = 0, t = 0; i < joint.NumCoordinates(); ++i) {
    if (joint.Kind(i) == CoordinateKind::kRotation) {
      const Vec3 th(xi[t], xi[t + 1], xi[t + 2]);
      const double n = th.norm();
      const Quat q = n > 0 ? Quat(Eigen::AngleAxisd(n, th / n)) : Quat::Identity();
      c.insert(c.end(), {q.w(), q.x(), q.y(), q.z()});
      t += 3;
    } else {
      c.push_back(xi[t++]);
    }
  }
  return c;
}

// The joint law's gradient with respect to omega_P and to the tangent of the coordinates (a
// rotation block turns as q <- exp(w) q, models/problem.h's Retract), by forward
// differentiation of its energy Potential(q_P, coords, no load): independent of the joint's
// hand-written PotentialGradient, which the solvers use, so that verify checks that too.
void LawGradient(const JointModel& joint, const double* q_P, const double* c, double* g_w,
                 double* g_c) {
  static_assert(3 + kMaxJointTangent <= kJetStride);
  JetD dq[4] = {JetD(1.0), JetD(0.0, 0) * 0.5, JetD(0.0, 1) * 0.5, JetD(0.0, 2) * 0.5};
  JetD qP0[4] = {JetD(q_P[0]), JetD(q_P[1]), JetD(q_P[2]), JetD(q_P[3])}, qP[4];
  QuatMul(dq, qP0, qP);  // exp(w) q_P to first order
  JetD cj[kMaxJointAmbient];
  for (int i = 0, a = 0, t = 3; i < joint.NumCoordinates(); ++i) {
    if (joint.Kind(i) == CoordinateKind::kRotation) {
      const JetD d[4] = {JetD(1.0), JetD(0.0, t) * 0.5, JetD(0.0, t + 1) * 0.5,
                         JetD(0.0, t + 2) * 0.5};
      const JetD q0[4] = {JetD(c[a]), JetD(c[a + 1]), JetD(c[a + 2]), JetD(c[a + 3])};
      QuatMul(d, q0, cj + a);
      a += 4;
      t += 3;
    } else {
      cj[a] = JetD(c[a], t);
      ++a;
      ++t;
    }
  }
  const JetD e = joint.Potential(qP, cj, TransmittedLoad{});
  for (int i = 0; i < 3; ++i) g_w[i] = e.v[i];
  for (int i = 0; i < joint.TangentSize(); ++i) g_c[i] = e.v[3 + i];
}

// Joint equilibrium for the child's start force and moment (N_C, M_C, child directors):
// PullBack(f, mu).coords - dQ/dcoords = 0, f = R_C(0) N_C, mu = R_C(0) M_C, R_C(0) from
// ChildFrame. Returns the residual and, in n_P and m_P, the parent's end force and moment.
VecX JointResidual(const JointModel& joint, const NodeFrame& parent, const std::vector<double>& xi,
                   const Vec3& N_C, const Vec3& M_C, Vec3* n_P, Vec3* m_P) {
  const std::vector<double> c = Ambient(joint, xi);
  double r_P[3] = {parent.r_W[0], parent.r_W[1], parent.r_W[2]}, q_P[4], r_C[3], q_C[4];
  QuatToArray(parent.q, q_P);
  joint.ChildFrame(r_P, q_P, c.data(), r_C, q_C);
  const Quat qc(q_C[0], q_C[1], q_C[2], q_C[3]);
  const Vec3 f = qc * N_C, mu = qc * M_C;
  const int n = joint.TangentSize();
  double g_w[3], g_c[kMaxJointTangent], q_w[3], q_c[kMaxJointTangent];
  joint.PullBack(q_P, c.data(), f.data(), mu.data(), g_w, g_c);
  LawGradient(joint, q_P, c.data(), q_w, q_c);
  VecX res(n);
  for (int i = 0; i < n; ++i) res[i] = g_c[i] - q_c[i];
  *n_P = f;
  *m_P = Vec3(g_w[0] - q_w[0], g_w[1] - q_w[1], g_w[2] - q_w[2]);
  return res;
}

// Newton with a central-difference Jacobian on the joint's tangent parameters, from `xi`.
bool SolveJoint(const JointModel& joint, const NodeFrame& parent, const Vec3& N_C, const Vec3& M_C,
                double scale, std::vector<double>* xi, Vec3* n_P, Vec3* m_P) {
  const int n = joint.TangentSize();
  if (n == 0) {
    JointResidual(joint, parent, *xi, N_C, M_C, n_P, m_P);
    return true;
  }
  for (int it = 0; it < 60; ++it) {
    const VecX r = JointResidual(joint, parent, *xi, N_C, M_C, n_P, m_P);
    if (r.lpNorm<Eigen::Infinity>() <= 1e-13 * scale) return true;
    Eigen::MatrixXd J(n, n);
    Vec3 tn, tm;
    for (int j = 0; j < n; ++j) {
      std::vector<double> p = *xi, m = *xi;
      const double h = 1e-6;
      p[j] += h;
      m[j] -= h;
      J.col(j) = (JointResidual(joint, parent, p, N_C, M_C, &tn, &tm) -
                  JointResidual(joint, parent, m, N_C, M_C, &tn, &tm)) /
                 (2 * h);
    }
    const VecX step = J.fullPivLu().solve(-r);
    if (!step.allFinite()) return false;
    const double size = step.lpNorm<Eigen::Infinity>(), cap = 0.3;
    for (int j = 0; j < n; ++j) (*xi)[j] += size > cap ? step[j] * cap / size : step[j];
  }
  return false;
}

// The manufactured chain (header): fields, joint coordinates, tip force, and the frames at the
// positions each mesh needs.
struct Manufactured {
  std::vector<BeamField> beams;
  std::vector<std::vector<double>> xi;  // joints' tangent parameters
  Vec3 tip_force_W = Vec3::Zero();
  std::vector<NodeFrame> starts, ends;  // each beam's frames at s = 0 and s = l
  std::vector<double> xi_support;       // a joint support's tangent parameters
  double pivot_angle = 0;               // a pivot support's angle phi_0, rad
  // Per beam, the scale of its start wrench (DesignBeam's start_scale; on beam 0 a joint
  // support's, else 1).
  std::vector<double> wrench_scale;
};

// The largest of a joint's coordinates relative to what verify allows: turns 0.5 rad, slides
// half their stop (0.1 L without one, L the chain's length); a larger one could make the solvers
// find another equilibrium of the chain, or the joint's law have no solution (a cosine pivot).
double CoordinateRatio(const JointModel& joint, const std::vector<double>& xi, double L) {
  const std::vector<double> c = Ambient(joint, xi);
  double worst = 0;
  for (int i = 0, a = 0; i < joint.NumCoordinates(); a += AmbientSize(joint.Kind(i)), ++i) {
    if (joint.Kind(i) == CoordinateKind::kRotation)
      worst = std::max(
          worst, Quat(c[a], c[a + 1], c[a + 2], c[a + 3]).angularDistance(Quat::Identity()) / 0.5);
    else if (joint.Kind(i) == CoordinateKind::kAngle)
      worst = std::max(worst, std::abs(c[a]) / 0.5);
    else
      worst = std::max(worst, std::abs(c[a]) / std::max(std::isfinite(joint.UpperBound(i))
                                                            ? 0.5 * joint.UpperBound(i)
                                                            : 0.1 * L,
                                                        1e-300));
  }
  return worst;
}

Manufactured Build(const Scene& scene, const Problem& p0, double amp) {
  const int nb = static_cast<int>(scene.beams.size());
  Manufactured m;
  m.xi.resize(scene.joints.size());
  for (int k = 0; k < p0.num_joints(); ++k) m.xi[k].assign(p0.joint(k).TangentSize(), 0.0);
  const auto ref = NodeFrames(p0, p0.x_ref());
  for (int b = 0; b < nb; ++b) {
    m.starts.push_back(ref[b].front());
    m.ends.push_back(ref[b].back());
  }
  m.beams.resize(nb);
  m.wrench_scale.assign(nb, 1.0);
  const SupportModel& support = p0.support();
  if (support.joint) m.xi_support.assign(support.joint->TangentSize(), 0.0);
  if (support.type == SupportType::kPivot) m.pivot_angle = amp;
  for (int pass = 0; pass < 40; ++pass) {
    // Statics from the tip backwards, with the parents' end frames of the last pass.
    const BeamSpec& last = scene.beams[nb - 1];
    Vec3 K_end = last.section.curvature0;
    Vec3 N_end(0.3 * amp * last.section.EI1 / (last.length * last.length),
               -0.2 * amp * last.section.EI2 / (last.length * last.length),
               amp * std::max(last.section.EI1, last.section.EI2) / (last.length * last.length));
    const Vec3 tip_N = N_end;
    double change = 0;
    // A soft joint moves far under the wrench the child's start transmits: that wrench is
    // scaled down (DesignBeam) until the joint's law has an equilibrium with moderate
    // coordinates (CoordinateRatio); where scaling does not help, Verify reduces the amplitude.
    // Beam b is the joint's child, `parent` the parent's end frame; the parent's end force and
    // moment (world) into n_P, m_P.
    auto design_child = [&](int b, const JointModel& joint, const NodeFrame& parent,
                            const std::string& key, int line, std::vector<double>* xi_out,
                            Vec3* n_P, Vec3* m_P) {
      double previous_ratio = HUGE_VAL;
      for (int attempt = 0;; ++attempt) {
        m.beams[b] = DesignBeam(scene.beams[b], K_end, N_end, amp, b, m.wrench_scale[b]);
        const BeamField& f = m.beams[b];
        Vec3 N0, dN0;
        f.Force(0, &N0, &dN0);
        const Vec3 M0 = f.Moment(0);
        // The joint's equations are resolved relative to the wrench it carries (not to the
        // section: a scaled wrench would be "solved" at any coordinates).
        const double scale =
            std::max({M0.norm(), N0.norm() * f.l, 1e-12 * f.D.maxCoeff() / f.l, 1e-300});
        std::vector<double> xi = *xi_out;
        const bool solved = SolveJoint(joint, parent, N0, M0, scale, &xi, n_P, m_P);
        const double ratio = solved ? CoordinateRatio(joint, xi, scene.TotalLength()) : HUGE_VAL;
        if (solved && ratio <= 1) {
          *xi_out = xi;
          return;
        }
        // A coordinate that a cut of the wrench does not move (the torsion M3(0), which the
        // torsion integral ties to the chain downstream, DesignBeam) is left to the amplitude.
        const bool stuck = solved && previous_ratio < HUGE_VAL && ratio > 0.9 * previous_ratio;
        if (attempt >= 60 || m.wrench_scale[b] < 1e-14 || stuck)
          throw InputError(scene.file, line, key,
                           "verify: the joint's law has no equilibrium with moderate coordinates "
                           "for the manufactured force and moment (a free joint, or a soft one "
                           "turned by torsion from downstream; try a smaller --amplitude)");
        previous_ratio = ratio;
        m.wrench_scale[b] *= solved ? 0.8 / ratio : 0.1;
        if (!solved) xi_out->assign(joint.TangentSize(), 0.0);
      }
    };
    for (int b = nb - 1; b >= 0; --b) {
      if (b == 0) {
        if (support.joint) {  // a joint whose parent is the fixed frame (0, q_ref)
          const std::vector<double> before = m.xi_support;
          Vec3 n_P, m_P;
          design_child(0, *support.joint, NodeFrame{Vec3::Zero(), support.q_ref}, "support",
                       scene.support.line, &m.xi_support, &n_P, &m_P);
          for (size_t i = 0; i < before.size(); ++i)
            change = std::max(change, std::abs(before[i] - m.xi_support[i]));
        } else {
          const bool pivot = support.type == SupportType::kPivot;
          m.beams[b] = DesignBeam(scene.beams[b], K_end, N_end, amp, b, 1.0,
                                  pivot ? support.axis_index : -1);
        }
        break;
      }
      const std::vector<double> before = m.xi[b - 1];
      Vec3 n_P, m_P;
      design_child(b, p0.joint(b - 1), m.ends[b - 1], "joints[" + std::to_string(b - 1) + "]",
                   scene.beams[b].line, &m.xi[b - 1], &n_P, &m_P);
      for (size_t i = 0; i < before.size(); ++i)
        change = std::max(change, std::abs(before[i] - m.xi[b - 1][i]));
      const Quat& qP = m.ends[b - 1].q;
      N_end = qP.conjugate() * n_P;
      const Vec3 M_end = qP.conjugate() * m_P;
      const Section& ps = scene.beams[b - 1].section;
      K_end = M_end.cwiseQuotient(ps.D()) + ps.curvature0;
    }
    // Kinematics forwards from the support.
    double frame_change = 0;
    for (int b = 0; b < nb; ++b) {
      if (b == 0 && support.type == SupportType::kPivot) {
        double r0[3], q0[4];
        support.Frame(&m.pivot_angle, r0, q0);
        m.starts[0].q = Quat(q0[0], q0[1], q0[2], q0[3]);
      }
      if (b == 0 && support.joint) {
        const std::vector<double> c = Ambient(*support.joint, m.xi_support);
        double r_C[3], q_C[4];
        support.JointFrame(c.data(), r_C, q_C);
        m.starts[0].r_W = Vec3(r_C[0], r_C[1], r_C[2]);
        m.starts[0].q = Quat(q_C[0], q_C[1], q_C[2], q_C[3]);
      }
      if (b > 0) {
        const std::vector<double> c = Ambient(p0.joint(b - 1), m.xi[b - 1]);
        double r_P[3], q_P[4], r_C[3], q_C[4];
        for (int i = 0; i < 3; ++i) r_P[i] = m.ends[b - 1].r_W[i];
        QuatToArray(m.ends[b - 1].q, q_P);
        p0.joint(b - 1).ChildFrame(r_P, q_P, c.data(), r_C, q_C);
        m.starts[b].r_W = Vec3(r_C[0], r_C[1], r_C[2]);
        m.starts[b].q = Quat(q_C[0], q_C[1], q_C[2], q_C[3]);
      }
      const NodeFrame end = Integrate(m.beams[b], m.starts[b], {m.beams[b].l}).back();
      frame_change = std::max(frame_change, end.q.angularDistance(m.ends[b].q));
      m.ends[b] = end;
    }
    m.tip_force_W = m.ends[nb - 1].q * tip_N;
    if (pass > 0 && change <= 1e-14 && frame_change <= 1e-14) return m;
  }
  throw InputError(scene.file, 0, "joints",
                   "verify: the manufactured statics and kinematics did not reach a fixed point "
                   "in 40 passes (joints with axes fixed in space)");
}

// f_W(s) = R(s) f(s) of one beam as a polynomial in s / l (see VerifyResult::
// density_polynomials); *error gets the largest residual at 201 equispaced points.
std::vector<Vec3> FitDensity(const BeamField& f, const NodeFrame& start, double* error) {
  std::vector<double> check;
  for (int i = 0; i <= 200; ++i) check.push_back(f.l * i / 200);
  const std::vector<NodeFrame> at_check = Integrate(f, start, check);
  std::vector<Vec3> best;
  *error = INFINITY;
  for (int degree = 6; degree <= 14; ++degree) {
    const int m = 4 * (degree + 1);
    std::vector<double> s(m);
    for (int j = 0; j < m; ++j) s[j] = f.l * (1 - std::cos(M_PI * (j + 0.5) / m)) / 2;  // rising
    const std::vector<NodeFrame> frames = Integrate(f, start, s);
    Eigen::MatrixXd V(m, degree + 1), F(m, 3);
    for (int j = 0; j < m; ++j) {
      double p = 1;
      for (int k = 0; k <= degree; ++k, p *= s[j] / f.l) V(j, k) = p;
      F.row(j) = (frames[j].q * f.Density(s[j])).transpose();
    }
    const Eigen::MatrixXd c = V.colPivHouseholderQr().solve(F);
    std::vector<Vec3> poly(degree + 1);
    for (int k = 0; k <= degree; ++k) poly[k] = c.row(k).transpose();
    double worst = 0;
    for (size_t i = 0; i < check.size(); ++i) {
      const Vec3 v = PolynomialAt(poly, check[i] / f.l);
      worst = std::max(worst, (v - at_check[i].q * f.Density(check[i])).norm());
    }
    if (worst < *error) {
      *error = worst;
      best = poly;
    }
  }
  return best;
}

// Joint errors at or below this (rad, or / L) on the last two meshes are rounding: exact.
constexpr double kExactFloor = 1e-11;

}  // namespace

// The range of the amplitude taken from a scene: above 0.3 rad a free pivot support about a
// bending director has other equilibria that the solvers find, and the observed orders of some
// joints swing where the leading error terms nearly cancel; below 0.15 the extrapolated errors
// of the coarse meshes reach the solves' floor (docs/cli.md#verify).
constexpr double kSceneAmplitudeMin = 0.15, kSceneAmplitudeMax = 0.3;

double SceneAmplitude(const Scene& scene, std::string* source) {
  if (scene.loads.empty()) {
    *source = "default (the scene has no loads)";
    return kSceneAmplitudeMax;
  }
  AssemblyOptions ao;
  ao.elements_override = kSceneAmplitudeElements;
  const Problem p(scene, ao);
  VecX x = p.x_ref();
  SolverOptions options;  // the default solver's defaults, bounded in time
  options.max_seconds = kSceneAmplitudeSeconds;
  const Report report = MakeSolver("newton-rtr")->Solve(p, options, &x);
  if (!report.converged()) {
    *source = "default (the scene's own solve did not converge: " + ToString(report.status) + ")";
    return kSceneAmplitudeMax;
  }
  const auto frames = NodeFrames(p, x);
  double largest = 0;
  for (size_t b = 0; b < frames.size(); ++b) {
    const BeamSpec& beam = scene.beams[b];
    const double h = beam.length / (frames[b].size() - 1);
    for (size_t n = 0; n + 1 < frames[b].size(); ++n) {
      const Eigen::AngleAxisd rel(frames[b][n].q.conjugate() * frames[b][n + 1].q);
      const Vec3 K = rel.angle() * rel.axis() / h;
      largest = std::max(largest, beam.length * (K - beam.section.curvature0).norm());
    }
  }
  *source = "scene";
  return std::clamp(largest, kSceneAmplitudeMin, kSceneAmplitudeMax);
}

VerifyResult Verify(const Scene& scene_in, const Solver& solver, const SolverOptions& so,
                    const VerifyOptions& o) {
  for (const BeamSpec& b : scene_in.beams)
    if (b.section.GA1 != b.section.GA2)
      throw InputError(scene_in.file, b.line, "section",
                       "verify: the manufactured torsion is a polynomial only for GA1 = GA2; "
                       "this beam has GA1 = " +
                           std::to_string(b.section.GA1) +
                           ", GA2 = " + std::to_string(b.section.GA2));
  Scene scene = scene_in;
  scene.loads.clear();
  const Problem p0(scene);
  const bool pivot = p0.support().type == SupportType::kPivot;
  if (pivot && p0.support().axis_index == 2)
    throw InputError(scene_in.file, scene_in.support.line, "support",
                     "verify: a pivot support about the first beam's own axis (a torsion pivot) "
                     "is not manufactured (the torsion at its start is the chain's), expected an "
                     "axis along a bending director");
  VerifyResult res;
  // Every set of joint coordinates: the joints', then a joint support's.
  std::vector<const JointModel*> models;
  for (int k = 0; k < p0.num_joints(); ++k) models.push_back(&p0.joint(k));
  if (p0.support().joint) models.push_back(p0.support().joint.get());
  const int nm = static_cast<int>(models.size());
  auto manufactured_xi = [&](const Manufactured& mf, int k) -> const std::vector<double>& {
    return k < p0.num_joints() ? mf.xi[k] : mf.xi_support;
  };
  res.has_joints = nm > 0 || pivot;
  // The amplitude is reduced until every joint coordinate is moderate (CoordinateRatio), where
  // scaling a joint's transmitted wrench (Build) did not make it so.
  Manufactured m;
  double amp = o.amplitude;
  res.amplitude_source = "option";
  if (amp <= 0) amp = SceneAmplitude(scene_in, &res.amplitude_source);
  for (int attempt = 0;; ++attempt) {
    try {
      m = Build(scene, p0, amp);
    } catch (const InputError&) {
      if (attempt >= 12) throw;
      amp *= 0.5;
      continue;
    }
    double worst = 0;  // the largest coordinate relative to its allowance
    for (int k = 0; k < nm; ++k)
      worst =
          std::max(worst, CoordinateRatio(*models[k], manufactured_xi(m, k), scene.TotalLength()));
    if (worst <= 1) break;
    if (attempt >= 12)
      throw InputError(scene.file, 0, "joints",
                       "verify: no amplitude down to " + std::to_string(amp) +
                           " keeps the manufactured joint coordinates moderate");
    amp *= 0.8 / worst;
  }
  res.amplitude = amp;
  for (int k = 0; k < p0.num_joints(); ++k)
    res.joint_wrench_scales.push_back(m.wrench_scale[k + 1]);
  res.support_wrench_scale = m.wrench_scale[0];
  std::vector<std::vector<double>> exact_coords;  // per entry of `models`
  for (int k = 0; k < nm; ++k) exact_coords.push_back(Ambient(*models[k], manufactured_xi(m, k)));
  res.joint_coordinates.assign(exact_coords.begin(), exact_coords.begin() + p0.num_joints());
  if (p0.support().joint) res.support_coordinates = exact_coords.back();
  if (pivot) res.support_coordinates = {m.pivot_angle};
  const double L = scene.TotalLength();
  const int nb = static_cast<int>(scene.beams.size());
  {
    double worst = 0, largest = 0;
    for (int b = 0; b < nb; ++b) {
      double e = 0;
      res.density_polynomials.push_back(FitDensity(m.beams[b], m.starts[b], &e));
      worst = std::max(worst, e);
      for (int i = 0; i <= 20; ++i)
        largest = std::max(largest, m.beams[b].Density(m.beams[b].l * i / 20).norm());
    }
    res.density_fit_error = largest > 0 ? worst / largest : worst;
    res.tip_force_W = m.tip_force_W;
  }
  // Solves the manufactured problem on N elements per beam: the report, the nodal frames and
  // the joints' ambient coordinates; `exact` gets the manufactured frames at the nodes.
  struct Solved {
    Report report;
    std::vector<std::vector<NodeFrame>> frames, exact;
    std::vector<std::vector<double>> coords;
    double pivot_angle = 0;
  };
  // The density's consistent lumping (as models/load_lumping.h), 4 Gauss points per element.
  const QuadratureRule gauss = GaussLegendre01(4);
  auto solve_on = [&](int N, const SolverOptions& opt) {
    Solved out;
    AssemblyOptions ao;
    ao.elements_override = N;
    out.exact.resize(nb);
    for (int b = 0; b < nb; ++b) {
      const BeamField& f = m.beams[b];
      const double h = f.l / N;
      std::vector<double> s;  // nodes and Gauss points, in order
      for (int e = 0; e < N; ++e) {
        s.push_back(e * h);
        for (double t : gauss.t) s.push_back((e + t) * h);
      }
      s.push_back(f.l);
      const std::vector<NodeFrame> frames = Integrate(f, m.starts[b], s);
      std::vector<Vec3> F(N + 1, Vec3::Zero());
      for (int e = 0; e < N; ++e) {
        out.exact[b].push_back(frames[5 * e]);
        for (int g = 0; g < 4; ++g) {
          const Vec3 fW = frames[5 * e + 1 + g].q * f.Density((e + gauss.t[g]) * h);
          const double w = gauss.w[g] * h, t = o.wrong_lumping ? 0.0 : gauss.t[g];
          F[e] += w * (1 - t) * fW;
          F[e + 1] += w * t * fW;
        }
      }
      out.exact[b].push_back(frames.back());
      if (b == nb - 1) F[N] += m.tip_force_W;
      for (int n = 0; n <= N; ++n) ao.extra_forces.push_back({b, n, F[n]});
    }
    const Problem p(scene, ao);
    VecX x = p.x_ref();
    out.report = solver.Solve(p, opt, &x);
    out.frames = NodeFrames(p, x);
    if (pivot) out.pivot_angle = x[p.blocks()[p.support().block].offset];
    for (int k = 0; k < nm; ++k) {
      std::vector<double> c(models[k]->AmbientSize());
      if (k < p.num_joints())
        JointCoordinates(p, k, x, c.data());
      else
        SupportCoordinates(p, x, c.data());
      out.coords.push_back(c);
    }
    return out;
  };
  // The Richardson combination sum_i w_i x_i of the solves at N, 2N (, 4N) on the coarsest
  // nodes (node n of mesh i is its node n 2^i): positions and slides entrywise, a rotation q as
  // f exp(sum_i w_i log(f^-1 q_i)) about the finest one f (for two levels exp(log(f c^-1) / 3) f).
  auto extrapolated = [&](const std::vector<Solved>& s) {
    const std::vector<double> w = RichardsonWeights(static_cast<int>(s.size()));
    auto combine = [&](const Quat& f, auto q_of) {
      Vec3 v = Vec3::Zero();
      for (size_t i = 0; i < s.size(); ++i) {
        const Eigen::AngleAxisd d(f.conjugate() * q_of(s[i], i));
        v += w[i] * d.angle() * d.axis();
      }
      return v.norm() > 0 ? (f * Quat(Eigen::AngleAxisd(v.norm(), v.normalized()))).normalized()
                          : f;
    };
    Solved e = s.front();
    std::vector<Report> reports;  // every level must converge
    for (const Solved& level : s) reports.push_back(level.report);
    e.report = CombineReports(reports);
    for (int b = 0; b < nb; ++b)
      for (size_t n = 0; n < e.frames[b].size(); ++n) {
        Vec3 r = Vec3::Zero();
        for (size_t i = 0; i < s.size(); ++i) r += w[i] * s[i].frames[b][n << i].r_W;
        e.frames[b][n].r_W = r;
        e.frames[b][n].q =
            combine(s.back().frames[b][n << (s.size() - 1)].q,
                    [&](const Solved& l, size_t i) { return l.frames[b][n << i].q; });
      }
    e.pivot_angle = 0;
    for (size_t l = 0; l < s.size(); ++l) e.pivot_angle += w[l] * s[l].pivot_angle;
    for (int k = 0; k < nm; ++k) {
      const JointModel& j = *models[k];
      for (int i = 0, a = 0; i < j.NumCoordinates(); a += AmbientSize(j.Kind(i)), ++i) {
        auto quat = [&](const Solved& l, size_t) {
          const std::vector<double>& c = l.coords[k];
          return Quat(c[a], c[a + 1], c[a + 2], c[a + 3]);
        };
        if (j.Kind(i) == CoordinateKind::kRotation) {
          const Quat q = combine(quat(s.back(), 0), quat);
          e.coords[k][a] = q.w(), e.coords[k][a + 1] = q.x(), e.coords[k][a + 2] = q.y(),
          e.coords[k][a + 3] = q.z();
        } else {
          double v = 0;
          for (size_t l = 0; l < s.size(); ++l) v += w[l] * s[l].coords[k][a];
          e.coords[k][a] = v;
        }
      }
    }
    return e;
  };
  const int levels = o.extrapolate_levels;
  if (levels) RichardsonWeights(levels);  // throws on a level count it has no weights for
  res.expected_order = levels ? 2 * levels : 2;
  // One level: the solves at N (, 2N, 4N), their extrapolation, its errors.
  auto level_at = [&](int N, const SolverOptions& opt, std::vector<std::vector<NodeFrame>>* exact) {
    std::vector<Solved> solves;
    for (int i = 0; i < std::max(levels, 1); ++i) solves.push_back(solve_on(N << i, opt));
    const Solved sv = levels ? extrapolated(solves) : solves[0];
    VerifyLevel lv;
    lv.elements = N;
    lv.report = sv.report;
    for (int b = 0; b < nb; ++b)
      for (size_t n = 0; n < sv.frames[b].size(); ++n) {
        lv.position_error =
            std::max(lv.position_error, (sv.frames[b][n].r_W - sv.exact[b][n].r_W).norm() / L);
        lv.rotation_error =
            std::max(lv.rotation_error, sv.frames[b][n].q.angularDistance(sv.exact[b][n].q));
      }
    if (pivot) lv.joint_error = std::abs(sv.pivot_angle - m.pivot_angle);
    for (int k = 0; k < nm; ++k) {
      const std::vector<double>&c = sv.coords[k], &e = exact_coords[k];
      const JointModel& j = *models[k];
      for (int i = 0, a = 0; i < j.NumCoordinates(); a += AmbientSize(j.Kind(i)), ++i) {
        double d = 0;
        if (j.Kind(i) == CoordinateKind::kRotation)
          d = Quat(c[a], c[a + 1], c[a + 2], c[a + 3])
                  .angularDistance(Quat(e[a], e[a + 1], e[a + 2], e[a + 3]));
        else
          d = std::abs(c[a] - e[a]) / (j.Kind(i) == CoordinateKind::kSlide ? L : 1.0);
        lv.joint_error = std::max(lv.joint_error, d);
      }
    }
    if (exact) *exact = sv.exact;
    return lv;
  };
  for (int N : o.elements) res.levels.push_back(level_at(N, so, &res.exact_nodes));
  const size_t n = res.levels.size();
  bool converged = true;
  for (const VerifyLevel& lv : res.levels) converged = converged && lv.report.converged();
  // The order of one error from the last two meshes whose errors are above what the solves
  // resolve, 10 times the solver's tolerance (the extrapolated errors of the finest meshes
  // reach it: 1e-11 at N = 64); from the last two meshes if fewer are above it.
  const double floor = 10 * so.tolerance;
  auto order = [&](double VerifyLevel::*error) {
    size_t last = n - 1;
    while (last >= 2 && res.levels[last].*error <= floor) --last;
    const VerifyLevel &a = res.levels[last - 1], &b = res.levels[last];
    res.order_meshes = std::max(res.order_meshes, static_cast<int>(n - 1 - last));
    return std::log(a.*error / b.*error) / std::log(double(b.elements) / a.elements);
  };
  if (n >= 2) {
    res.order_position = order(&VerifyLevel::position_error);
    res.order_rotation = order(&VerifyLevel::rotation_error);
    res.joints_exact = res.has_joints && std::max(res.levels[n - 2].joint_error,
                                                  res.levels[n - 1].joint_error) <= kExactFloor;
    res.order_joints = res.has_joints && !res.joints_exact ? order(&VerifyLevel::joint_error) : 0;
  }
  const double expected = res.expected_order;
  auto near = [expected](double order) { return std::abs(order - expected) <= 0.1 * expected; };
  // Joint errors that never rise above the solves' floor and show no order may be the solves'
  // own (a slide inside a stop at 1e-9 L is itself below that floor; the discrete chain carries
  // its force exactly): the finest mesh is solved again 100 times tighter, and the joints are
  // exact if their error falls 10 times. An error of the model (a wrong law) stays.
  if (n >= 2 && res.has_joints && !res.joints_exact && !near(res.order_joints)) {
    double largest = 0;
    for (const VerifyLevel& lv : res.levels) largest = std::max(largest, lv.joint_error);
    if (largest <= floor && converged) {
      SolverOptions tight = so;
      tight.tolerance = so.tolerance / 100;
      const VerifyLevel finer = level_at(res.levels.back().elements, tight, nullptr);
      if (finer.report.converged() && finer.joint_error <= res.levels.back().joint_error / 10) {
        res.joints_exact = true;
        res.joints_resolved_tighter = true;
      }
    }
  }
  res.passed = converged && n >= 2 && near(res.order_position) && near(res.order_rotation) &&
               (!res.has_joints || res.joints_exact || near(res.order_joints));
  if (!converged) res.message = "a solve did not converge";
  return res;
}

std::vector<int> DefaultVerifyMeshes(int levels) {
  return levels >= 3 ? std::vector<int>{2, 4, 8, 16} : std::vector<int>{8, 16, 32, 64};
}

nlohmann::json VerifyToJson(const Scene& scene, const std::string& solver, const VerifyResult& r) {
  nlohmann::json levels = nlohmann::json::array();
  for (const VerifyLevel& lv : r.levels) {
    nlohmann::json l = {{"elements", lv.elements},
                        {"position_error", lv.position_error},
                        {"rotation_error", lv.rotation_error},
                        {"status", ToString(lv.report.status)},
                        {"iterations", lv.report.iterations}};
    if (r.has_joints) l["joint_error"] = lv.joint_error;
    levels.push_back(l);
  }
  nlohmann::json orders = {{"position", r.order_position}, {"rotation", r.order_rotation}};
  if (r.has_joints)
    orders["joints"] = r.joints_exact ? nlohmann::json("exact") : nlohmann::json(r.order_joints);
  nlohmann::json out = {
      {"scene", scene.name},
      {"file", scene.file},
      {"solver", solver},
      {"kinematics", scene.kinematics == Kinematics::kMidpoint ? "midpoint" : "helicoidal"},
      {"extrapolate", r.expected_order > 2},
      {"extrapolate_levels", r.expected_order > 2 ? int(r.expected_order / 2) : 0},
      {"levels", levels},
      {"orders", orders},
      {"expected_order", r.expected_order},
      {"amplitude", r.amplitude},
      {"amplitude_source", r.amplitude_source},
      {"joint_wrench_scales", r.joint_wrench_scales},
      {"meshes_left_out", r.order_meshes},
      {"joint_coordinates", r.joint_coordinates},
      {"joints_resolved_tighter", r.joints_resolved_tighter},
      {"passed", r.passed},
      {"message", r.message},
      {"provenance", Provenance()}};
  if (!r.support_coordinates.empty()) {
    out["support_coordinates"] = r.support_coordinates;
    out["support_wrench_scale"] = r.support_wrench_scale;
  }
  return out;
}

}  // namespace jb
