// SPDX-License-Identifier: MIT
// Shooting reference solver (see shooting.h). Equation numbers (n) are the seed report's.
//
// Derivation: signs and frames
// ----------------------------
// All vectors are world components. n(s) and m(s) are the force, and the moment about r(s),
// that the part of the chain beyond s exerts on the part before s. Equilibrium of the part
// beyond s under the dead loads gives n(s) = (sum of the loads beyond s) and m(s) = (sum of
// their moments about r(s)), hence (7) n' = -f, m' = -r' x n, and the free end (10)
// n(l) = F_tip, m(l) = M_tip of the last beam. A tip force F_k (tip moment M_k) of a beam k
// that is not the last acts on the parent side of joint k, at r_k(l_k), so n and m jump there.
//
// Joint k, crossed through its JointModel alone (models/joints/joint_model.h), whatever its
// type: parent end (r_P, R_P), coordinates xi (the model's blocks: angles, slides, rotations),
// child start (r_C, R_C) = ChildFrame(r_P, R_P, xi). Its tangent map is
//   dr_C = dr_P + [J_r] (omega_P, dxi),   omega_C = [J_w] (omega_P, dxi)
// and PullBack(q_P, xi, f_C, mu_C) is its transpose: (g_omega_P, g_xi) = J^T [f_C; mu_C] (the
// r_P part is f_C). Q(xi, R_P) = PotentialGradient(q_P, xi, no load) is the joint's spring and
// (gQ_omega_P, gQ_xi) its gradient (the transmitted loads are the shot's n, m, not the model's
// TransmittedLoad). Stationarity of J + Q - L (29): hold every strain fixed and vary xi or the
// parent's end pose. Everything beyond the joint moves rigidly with the child's start frame, J
// does not change, and the dead loads beyond it do the work dL = n_C . dr_C + m_C . omega_C
// (n_C, m_C = n, m at the child's s = 0), plus F_k . dr_P + M_k . omega_P at the parent's tip.
// Hence, per tangent coordinate of xi and for the parent's end:
//   (E)  g_xi(n_C, m_C) = gQ_xi                          (J^T [n_C; m_C] = grad Q)
//   (P)  n_P = n_C + F_k,   m_P = g_omega_P(n_C, m_C) - gQ_omega_P + M_k
// with n_P, m_P = n, m at the parent's s = l. For the built-in joints (models/joints/
// composed_joint.h, universal_joint.cc, spherical_joint.cc) this is:
//  * pivot (13)-(15): g_phi = a . m_C, a = R_P e_a, so (E) is a . m_C = kappa sin(phi) (cosine law
//    Q = kappa (1 - cos phi), which is (25) with A_2 = -B_2 in the reference) or kappa phi.
//    Example: links along +x, axis +z, child of length l2 under a tip force (0, -F, 0):
//    a . m_C(0) = ((l2 cos phi, l2 sin phi, 0) x (0, -F, 0)).z = -F l2 cos phi, so
//    kappa sin phi = -F l2 cos phi: a downward load gives phi < 0;
//  * slide (30)-(31): g_delta = c . n_C, so (E) is c . n_C = kappa_slide delta; (P) gives
//      - space-fixed c: r_C does not turn with R_P, g_omega_P = m_C, m_P = m_C + M_k: the report's
//        moment continuity (30); the moment delta c x n_C of the offset is taken by the guide,
//        which is fixed in space (hence the report's "first approximation");
//      - convected c = R_P c_mat: dr_C = omega_P x (delta c), g_omega_P = m_C + delta c x n_C,
//        the moment about r_P, as across a rigid offset;
//  * universal: g_phi_k = a_k . m_C, (E) is Q_k'(phi_k) = a_k . m_C, g_omega_P = m_C;
//  * spherical: g_omega = R_P^T m_C (omega in the parent's end frame), (E) is
//    J_l^-T(theta) K theta = R_P^T m_C, g_omega_P = m_C.
// The shot runs from s = 0, so it knows m_P and needs m_C. PullBack is linear in (f_C, mu_C),
// g_omega_P(n_C, m_C) = A m_C + g_omega_P(n_C, 0) with A = d g_omega_P / d mu_C (three
// PullBacks of unit moments); A = I for every joint whose child turns with the parent
// (omega_C = omega_P + ...), all the built-in ones, and the crossing solves
//   m_C = A^-1 (m_P - M_k - g_omega_P(n_C, 0) + gQ_omega_P),   n_C = n_P - F_k.
// An active stop (33) (a scalar coordinate at LowerBound or UpperBound of the model) replaces
// its equation (E) by xi_i = bound; the stop's reaction is the missing generalised force,
// admissible while g_xi - gQ_xi pushes outward (>= 0 at the upper bound, <= 0 at the lower).
// Pivot support (9): R(0) = R_ref Rot(e_j0, phi0) with R_ref e_j0 = +-u0; phi0 spins the whole
// chain about u0 through the origin, so u0 . m(0) = 0.
//
// Unknowns: n(0), m(0), [phi0], then per joint its tangent coordinates, block after block (a
// scalar held at its stop is no unknown): an angle or a slide additively, a rotation block as
// omega in q_J = exp(omega) q_J,base (the block's retraction; q_J,base the rotation at the start
// of the root solve: a chart about the warm start, so a rotation may grow beyond pi across load
// steps; offset by 1 so that GSL's relative finite-difference step stays ~1e-8 rad). Equations:
// n(l) - F and m(l) - M at the last beam's end (10), [u0 . m(0)] (9), per joint (E) per free
// tangent coordinate. Everything is made dimensionless with the chain's length L and a load scale
// S: forces / S, moments / (S L), slides / L (and slide equations, forces, / S; the others,
// moments, / (S L)).
//
// Why the coordinates are outer unknowns rather than solved joint by joint inside the shot:
// (E) with the transmitted n_C, m_C known has several roots (kappa sin phi = a . m_C has two in
// a turn, a spherical joint's J_l^-T K theta = m as many), and an inner Newton would have to pick
// one and could jump between roots from one shot to the next, making the shot a discontinuous
// function of the outer unknowns. As outer unknowns of the one GSL root solve (the same unknowns
// and equations the four joints of the report always had here), the coordinates move
// continuously from the warm start along the load path, and the finite-difference Jacobian
// sees a smooth function.
#include "bench/cases/reference/shooting.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/load_lumping.h"
#include "models/rotation.h"

namespace jb {
namespace {

constexpr int kStateSize = 13;  // r (3), quaternion q = (w, x, y, z) of R (4), n (3), m (3)
// A reference director d_j is the pivot support's axis when |d_j . u0| >= 1 - kAxisAlignment.
constexpr double kAxisAlignment = 1e-9;
// A slide violates its stop when |delta| > B (1 + kStopSlack).
constexpr double kStopSlack = 1e-12;
// Sub-intervals per beam of the midpoint rule for the initial guess of m(0).
constexpr int kGuessSubsteps = 64;
// Halvings of a failed load increment before the solve gives up.
constexpr int kMaxHalvings = 10;
// Cap on the accepted plus rejected ODE steps per beam.
constexpr int kMaxOdeSteps = 1000000;

// exp(hat(omega)) as a rotation matrix; exact zero gives the identity (no division by |omega|).
Mat3 ExpSO3(const Vec3& omega) {
  const double angle = omega.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

Mat3 RotAbout(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Vec3::Unit(axis)).toRotationMatrix();
}

// One beam's data for the right-hand side of (6)-(7); loads already scaled by lambda.
struct BeamOde {
  double length = 0;
  Vec3 C_inv, D_inv;           // 1 / diag(GA1, GA2, EA), 1 / diag(EI1, EI2, GJ)
  Vec3 u0_mat;                 // reference curvature, material
  Vec3 f_W;                    // distributed dead force per unit length: its mean over the beam
  std::vector<Vec3> f_poly_W;  // the density's coefficients of (s / length)^k; empty: f_W
  double f_bound = 0;  // sum_k |c_k| / (k + 1) >= mean |f|: the density's scale (a mean can be 0)
  Vec3 ForceAt(double s) const {
    return f_poly_W.empty() ? f_W : PolynomialAt(f_poly_W, s / length);
  }
};

// A joint of any registered type, through its model (models/joints/joint_model.h).
struct JointData {
  std::shared_ptr<const JointModel> model;  // MakeJointModel(spec, q_P_ref, R_PC)
  std::vector<CoordinateKind> kinds;        // per block
  std::vector<double> zero;                 // the reference coordinates (0, identity)
  int tangent = 0;                          // tangent coordinates in all
};

// The scene, prepared for shooting at one load level.
struct Chain {
  std::vector<BeamOde> beams;
  std::vector<Vec3> tip_force_W, tip_moment_W;  // per beam, scaled by lambda
  // The crossings: a joint support first when there is one (joint_support), then the scene's
  // joints, joints[k + Offset()] between beams k and k + 1.
  std::vector<JointData> joints;
  bool joint_support = false;
  size_t Offset() const { return joint_support ? 1 : 0; }
  Mat3 R_ref0 = Mat3::Identity();  // beam 0 at s = 0 in the reference configuration
  bool pivot_support = false;
  int j0 = 0;                 // director of the pivot support
  Vec3 u0_W = Vec3::UnitZ();  // its axis
  double L = 1, S = 1;        // length and load scales
};

// The full set of shooting coordinates (unknown or held fixed).
struct Coordinates {
  Vec3 n0 = Vec3::Zero(), m0 = Vec3::Zero();
  double phi0 = 0;
  std::vector<std::vector<double>> joint;  // per joint, its ambient coordinates
};

// Which scalar blocks are held at a stop (then no unknown, no equation): per joint, per block.
using StopSet = std::vector<std::vector<bool>>;

struct BeamState {
  Vec3 r, n, m;
  Mat3 R;
};

// One integration of the whole chain from s = 0.
struct Shot {
  std::vector<ShootingBeamResult> poses;
  Vec3 n_end, m_end;  // at the last beam's end
  // Per joint and tangent coordinate: g_xi(n_C, m_C) - gQ_xi, the generalised force of (E).
  std::vector<std::vector<double>> joint_force;
};

// ---------------------------------------------------------------- the ODE (6)-(7)

int BeamRhs(double s, const double y[], double dyds[], void* params) {
  const BeamOde& beam = *static_cast<const BeamOde*>(params);
  const Vec3 f_W = beam.ForceAt(s);
  const Quat q(y[3], y[4], y[5], y[6]);
  const Mat3 R = q.normalized().toRotationMatrix();
  const Vec3 n(y[7], y[8], y[9]), m(y[10], y[11], y[12]);
  const Vec3 v_mat = Vec3::UnitZ() + beam.C_inv.cwiseProduct(R.transpose() * n);  // (6)
  const Vec3 u_mat = beam.u0_mat + beam.D_inv.cwiseProduct(R.transpose() * m);    // (6)
  const Vec3 r_s = R * v_mat;                                                     // (4)
  // R' = R hat(u)  <=>  q' = q (0, u) / 2                                          (3)
  const Vec3 qv(y[4], y[5], y[6]);
  const Vec3 dqv = 0.5 * (y[3] * u_mat + qv.cross(u_mat));
  const Vec3 m_s = -r_s.cross(n);  // (7)
  for (int i = 0; i < 3; ++i) {
    dyds[i] = r_s[i];
    dyds[4 + i] = dqv[i];
    dyds[7 + i] = -f_W[i];  // (7)
    dyds[10 + i] = m_s[i];
  }
  dyds[3] = -0.5 * qv.dot(u_mat);
  return GSL_SUCCESS;
}

// Preallocated gsl_odeiv2 objects, reused by every beam and every shot.
class OdeWorkspace {
 public:
  OdeWorkspace(double tolerance, double L, double S) {
    const double scale[kStateSize] = {L, L, L, 1, 1, 1, 1, S, S, S, S * L, S * L, S * L};
    std::copy(scale, scale + kStateSize, scale_abs_);
    step_ = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, kStateSize);
    // D_i = tol s_i + tol |y_i|: absolute tolerance in the units of each component.
    control_ =
        gsl_odeiv2_control_scaled_new(tolerance, tolerance, 1.0, 0.0, scale_abs_, kStateSize);
    evolve_ = gsl_odeiv2_evolve_alloc(kStateSize);
  }
  ~OdeWorkspace() {
    gsl_odeiv2_evolve_free(evolve_);
    gsl_odeiv2_control_free(control_);
    gsl_odeiv2_step_free(step_);
  }
  OdeWorkspace(const OdeWorkspace&) = delete;
  OdeWorkspace& operator=(const OdeWorkspace&) = delete;

  // Integrates y over [0, beam.length]; false if the integrator fails.
  bool Integrate(const BeamOde& beam, double y[kStateSize]) {
    gsl_odeiv2_system sys{BeamRhs, nullptr, kStateSize, const_cast<BeamOde*>(&beam)};
    gsl_odeiv2_step_reset(step_);
    gsl_odeiv2_evolve_reset(evolve_);
    double s = 0, h = beam.length / 16;  // fixed first step: the shot is a function of y(0)
    for (int steps = 0; s < beam.length; ++steps) {
      if (steps > kMaxOdeSteps) return false;
      if (gsl_odeiv2_evolve_apply(evolve_, control_, step_, &sys, &s, beam.length, &h, y) !=
          GSL_SUCCESS)
        return false;
    }
    return true;
  }

 private:
  double scale_abs_[kStateSize];
  gsl_odeiv2_step* step_ = nullptr;
  gsl_odeiv2_control* control_ = nullptr;
  gsl_odeiv2_evolve* evolve_ = nullptr;
};

// Turns GSL's abort-on-error handler off for the lifetime of the object (GSL's handler is
// process-wide: concurrent solves all set it off, which is benign).
class ScopedGslErrorsOff {
 public:
  ScopedGslErrorsOff() : previous_(gsl_set_error_handler_off()) {}
  ~ScopedGslErrorsOff() { gsl_set_error_handler(previous_); }

 private:
  gsl_error_handler_t* previous_;
};

bool IntegrateBeam(const BeamOde& beam, BeamState* state, OdeWorkspace* ws) {
  double y[kStateSize];
  const Quat q(state->R);
  const double q4[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 3; ++i) {
    y[i] = state->r[i];
    y[7 + i] = state->n[i];
    y[10 + i] = state->m[i];
  }
  std::copy(q4, q4 + 4, y + 3);
  if (!ws->Integrate(beam, y)) return false;
  state->r = Vec3(y[0], y[1], y[2]);
  state->R = Quat(y[3], y[4], y[5], y[6]).normalized().toRotationMatrix();
  state->n = Vec3(y[7], y[8], y[9]);
  state->m = Vec3(y[10], y[11], y[12]);
  return std::isfinite(y[0] + y[3] + y[7] + y[10]);
}

// ---------------------------------------------------------------- scene -> chain

bool PrepareBeams(const Scene& scene, double lambda, Chain* chain, std::string* error) {
  for (const BeamSpec& b : scene.beams) {
    const Section& sec = b.section;
    if (!(b.length > 0) || sec.C().minCoeff() <= 0 || sec.D().minCoeff() <= 0) {
      *error = "beam '" + b.id + "': length and all six stiffnesses must be > 0";
      return false;
    }
    chain->beams.push_back(
        {b.length, sec.C().cwiseInverse(), sec.D().cwiseInverse(), sec.curvature0, Vec3::Zero()});
  }
  const size_t nb = scene.beams.size();
  chain->tip_force_W.assign(nb, Vec3::Zero());
  chain->tip_moment_W.assign(nb, Vec3::Zero());
  for (const LoadSpec& load : scene.loads) {
    if (load.beam < 0 || load.beam >= static_cast<int>(nb)) {
      *error = "load on a beam index out of range";
      return false;
    }
    if (load.type == LoadType::kDistributedMoment) {
      // Conservative moments along a beam differ from dead ones by terms in the curvature
      // (docs/design.md); this reference integrates dead loads only.
      *error = "a distributed_moment: the shooting reference takes dead loads only";
      return false;
    }
    const Vec3 value = lambda * load.value_W;
    if (load.type == LoadType::kTipForce) chain->tip_force_W[load.beam] += value;
    if (load.type == LoadType::kTipMoment) chain->tip_moment_W[load.beam] += value;
    if (load.type == LoadType::kDistributedForce) {
      BeamOde& beam = chain->beams[load.beam];
      // The coefficients of all distributed forces on the beam add; a constant one is degree 0.
      const std::vector<Vec3> c =
          load.polynomial_W.empty() ? std::vector<Vec3>{load.value_W} : load.polynomial_W;
      if (beam.f_poly_W.size() < c.size()) beam.f_poly_W.resize(c.size(), Vec3::Zero());
      for (size_t k = 0; k < c.size(); ++k) {
        beam.f_poly_W[k] += lambda * c[k];
        beam.f_W += lambda * c[k] / static_cast<double>(k + 1);  // the mean of (s/l)^k is 1/(k+1)
        beam.f_bound += std::abs(lambda) * c[k].norm() / static_cast<double>(k + 1);
      }
    }
  }
  return true;
}

// The reference coordinates of a model: scalars 0, rotations the identity.
std::vector<double> ZeroCoordinates(const JointModel& model) {
  std::vector<double> zero;
  for (int i = 0; i < model.NumCoordinates(); ++i) {
    if (model.Kind(i) == CoordinateKind::kRotation) {
      zero.insert(zero.end(), {1.0, 0.0, 0.0, 0.0});
    } else {
      zero.push_back(0.0);
    }
  }
  return zero;
}

// Joints, each its model built from the parent's reference end frame (curved beams:
// R_start exp(l u0)) and the child's reference rotation R_PC.
// A crossing's model and block layout; false with "WHAT: reason" in *error if the model fails.
bool MakeJointData(const JointSpec& spec, const Quat& q_P_ref, const Mat3& R_PC,
                   const std::string& what, JointData* joint, std::string* error) {
  try {
    joint->model = MakeJointModel(spec, q_P_ref, R_PC);
  } catch (const std::exception& e) {
    *error = what + ": " + e.what();
    return false;
  }
  for (int i = 0; i < joint->model->NumCoordinates(); ++i)
    joint->kinds.push_back(joint->model->Kind(i));
  joint->zero = ZeroCoordinates(*joint->model);
  joint->tangent = joint->model->TangentSize();
  return true;
}

bool PrepareJoints(const Scene& scene, Chain* chain, std::string* error) {
  Mat3 R_start = chain->R_ref0;
  for (size_t k = 0; k + 1 < scene.beams.size(); ++k) {
    const BeamOde& beam = chain->beams[k];
    const Mat3 R_end = R_start * ExpSO3(beam.length * beam.u0_mat);
    JointData joint;
    if (!MakeJointData(scene.joints[k], Quat(R_end), scene.beams[k + 1].rotation,
                       "joint " + std::to_string(k), &joint, error))
      return false;
    // The child's reference start frame: ChildFrame at the reference coordinates.
    double q_P[4], q_C[4], r0[3] = {0, 0, 0}, r_C[3];
    QuatToArray(Quat(R_end), q_P);
    joint.model->ChildFrame(r0, q_P, joint.zero.data(), r_C, q_C);
    R_start = Quat(q_C[0], q_C[1], q_C[2], q_C[3]).normalized().toRotationMatrix();
    chain->joints.push_back(std::move(joint));
  }
  return true;
}

bool PrepareSupport(const Scene& scene, Chain* chain, std::string* error) {
  if (scene.support.type == SupportType::kJoint) {  // a joint whose parent frame is fixed
    JointData joint;
    if (!MakeJointData(scene.support.joint, Quat(chain->R_ref0), Mat3::Identity(), "support",
                       &joint, error))
      return false;
    chain->joints.insert(chain->joints.begin(), std::move(joint));
    chain->joint_support = true;
    return true;
  }
  if (scene.support.type != SupportType::kPivot) return true;
  chain->pivot_support = true;
  chain->u0_W = scene.support.axis_W.normalized();
  Eigen::Index j0 = 0;
  (chain->R_ref0.transpose() * chain->u0_W).cwiseAbs().maxCoeff(&j0);
  chain->j0 = static_cast<int>(j0);
  if (std::abs(chain->R_ref0.col(j0).dot(chain->u0_W)) < 1 - kAxisAlignment) {
    *error = "pivot support axis is parallel to no reference director of the first beam (9)";
    return false;
  }
  return true;
}

// Length scale L (the chain's length) and load scale S (forces, moments / L).
void SetScales(const Scene& scene, Chain* chain) {
  chain->L = scene.TotalLength();
  double S = 0;
  for (size_t k = 0; k < chain->beams.size(); ++k) {
    S += chain->tip_force_W[k].norm() + chain->tip_moment_W[k].norm() / chain->L +
         chain->beams[k].f_bound * chain->beams[k].length;
  }
  chain->S = S > 0 ? S : 1.0;
}

bool BuildChain(const Scene& scene, double lambda, Chain* chain, std::string* error) {
  if (scene.beams.empty() || scene.joints.size() + 1 != scene.beams.size()) {
    *error = "a chain needs beams and exactly one joint per consecutive pair";
    return false;
  }
  chain->R_ref0 = scene.beams[0].rotation;
  if (!PrepareBeams(scene, lambda, chain, error) || !PrepareJoints(scene, chain, error) ||
      !PrepareSupport(scene, chain, error))
    return false;
  SetScales(scene, chain);
  return true;
}

// ---------------------------------------------------------------- one shot

Mat3 StartFrame(const Chain& chain, double phi0) {
  if (!chain.pivot_support) return chain.R_ref0;   // (8)
  return chain.R_ref0 * RotAbout(chain.j0, phi0);  // (9)
}

// Child's start state from the parent's end state across joint k: (P) inverted for m_C, and the
// generalised forces of (E) (see the derivation above). False if the crossing is singular.
bool CrossJoint(const Chain& chain, size_t k, const Coordinates& x, const BeamState& end,
                BeamState* child, Shot* shot) {
  const size_t j = k + chain.Offset();  // the crossing's index
  const JointData& joint = chain.joints[j];
  const JointModel& model = *joint.model;
  const double* xi = x.joint[j].data();
  double q_P[4];
  QuatToArray(Quat(end.R), q_P);
  const int nt = joint.tangent;
  double g_w[3], g_xi[kMaxJointTangent], gQ_w[3], gQ_xi[kMaxJointTangent];
  model.PotentialGradient(q_P, xi, TransmittedLoad{}, gQ_w, gQ_xi);
  child->n = end.n - chain.tip_force_W[k];  // (P), (12), (30), (35) with the parent's tip force
  // A = d g_omega_P / d mu_C and g_omega_P(n_C, 0).
  const double zero[3] = {0, 0, 0};
  Mat3 A;
  for (int c = 0; c < 3; ++c) {
    double e[3] = {0, 0, 0};
    e[c] = 1;
    model.PullBack(q_P, xi, zero, e, g_w, g_xi);
    A.col(c) = Vec3(g_w[0], g_w[1], g_w[2]);
  }
  model.PullBack(q_P, xi, child->n.data(), zero, g_w, g_xi);
  const Vec3 b = end.m - chain.tip_moment_W[k] - Vec3(g_w[0], g_w[1], g_w[2]) +
                 Vec3(gQ_w[0], gQ_w[1], gQ_w[2]);
  if (A == Mat3::Identity()) {
    child->m = b;
  } else {
    const Eigen::FullPivLU<Mat3> lu(A);
    if (!lu.isInvertible()) return false;
    child->m = lu.solve(b);
  }
  // (E): the generalised forces J^T [n_C; m_C] - grad Q on the coordinates.
  model.PullBack(q_P, xi, child->n.data(), child->m.data(), g_w, g_xi);
  shot->joint_force[j].assign(nt, 0.0);
  for (int i = 0; i < nt; ++i) shot->joint_force[j][i] = g_xi[i] - gQ_xi[i];
  // The child's start frame.
  double q_C[4], r_C[3];
  model.ChildFrame(end.r.data(), q_P, xi, r_C, q_C);
  child->r = Vec3(r_C[0], r_C[1], r_C[2]);
  child->R = Quat(q_C[0], q_C[1], q_C[2], q_C[3]).normalized().toRotationMatrix();
  return std::isfinite(child->m.sum() + child->r.sum());
}

bool ShootChain(const Chain& chain, const Coordinates& x, OdeWorkspace* ws, Shot* shot) {
  const size_t nb = chain.beams.size();
  shot->poses.assign(nb, ShootingBeamResult{});
  shot->joint_force.assign(chain.joints.size(), {});
  BeamState state{Vec3::Zero(), x.n0, x.m0, StartFrame(chain, x.phi0)};
  if (chain.joint_support) {  // node 0 is the ground joint's child frame; (E) with n(0), m(0)
    const JointModel& model = *chain.joints[0].model;
    const double* xi = x.joint[0].data();
    double q_P[4], q_C[4], r_C[3], g_w[3], g_xi[kMaxJointTangent], gQ_w[3], gQ_xi[kMaxJointTangent];
    const double r0[3] = {0, 0, 0};
    QuatToArray(Quat(chain.R_ref0), q_P);
    model.ChildFrame(r0, q_P, xi, r_C, q_C);
    state.r = Vec3(r_C[0], r_C[1], r_C[2]);
    state.R = Quat(q_C[0], q_C[1], q_C[2], q_C[3]).normalized().toRotationMatrix();
    model.PotentialGradient(q_P, xi, TransmittedLoad{}, gQ_w, gQ_xi);
    model.PullBack(q_P, xi, x.n0.data(), x.m0.data(), g_w, g_xi);
    shot->joint_force[0].assign(chain.joints[0].tangent, 0.0);
    for (int i = 0; i < chain.joints[0].tangent; ++i) shot->joint_force[0][i] = g_xi[i] - gQ_xi[i];
  }
  for (size_t k = 0; k < nb; ++k) {
    shot->poses[k].start_position_W = state.r;
    shot->poses[k].start_R_W = state.R;
    if (!IntegrateBeam(chain.beams[k], &state, ws)) return false;
    shot->poses[k].tip_position_W = state.r;
    shot->poses[k].tip_R_W = state.R;
    if (k + 1 < nb) {
      BeamState child;
      if (!CrossJoint(chain, k, x, state, &child, shot)) return false;
      state = child;
    }
  }
  shot->n_end = state.n;
  shot->m_end = state.m;
  return true;
}

// Walks the blocks of joint k: f(block, kind, ambient offset, tangent offset).
template <typename F>
void ForEachBlock(const JointData& joint, F&& f) {
  int a = 0, t = 0;
  for (size_t i = 0; i < joint.kinds.size(); ++i) {
    f(i, joint.kinds[i], a, t);
    a += AmbientSize(joint.kinds[i]);
    t += TangentSize(joint.kinds[i]);
  }
}

// The dimensionless equations (see the top of the file).
std::vector<double> Equations(const Chain& chain, const StopSet& stops, const Coordinates& x,
                              const Shot& shot) {
  const Vec3 dn = (shot.n_end - chain.tip_force_W.back()) / chain.S;               // (10)
  const Vec3 dm = (shot.m_end - chain.tip_moment_W.back()) / (chain.S * chain.L);  // (10)
  std::vector<double> e = {dn[0], dn[1], dn[2], dm[0], dm[1], dm[2]};
  if (chain.pivot_support) e.push_back(chain.u0_W.dot(x.m0) / (chain.S * chain.L));  // (9)
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    ForEachBlock(chain.joints[k], [&](size_t i, CoordinateKind kind, int, int t) {
      if (stops[k][i]) return;
      // (E): a slide's is a force (31), an angle's or a rotation's a moment (14).
      const double scale = kind == CoordinateKind::kSlide ? chain.S : chain.S * chain.L;
      for (int c = 0; c < TangentSize(kind); ++c) e.push_back(shot.joint_force[k][t + c] / scale);
    });
  }
  return e;
}

// ---------------------------------------------------------------- unknowns <-> coordinates

// A rotation block's unknowns are u = omega + kChartOffset: GSL's finite-difference Jacobian
// steps each unknown by sqrt(eps) |u| (sqrt(eps) only at u = 0 exactly), so an omega near zero
// (a rotation component that vanishes at the root, or rounding of a warm start) would get a
// step of ~1e-24 and a meaningless column; about u = 1 the step is the absolute 1.5e-8 rad.
constexpr double kChartOffset = 1.0;

// The unknowns of `x`, the chart of its rotation blocks centred on x itself: scalars (slides
// / L) as they are, a rotation block's omega = 0 (q_J = exp(omega) q_J,base, q_J,base = x's).
std::vector<double> Pack(const Chain& chain, const StopSet& stops, const Coordinates& x) {
  const Vec3 n = x.n0 / chain.S, m = x.m0 / (chain.S * chain.L);
  std::vector<double> v = {n[0], n[1], n[2], m[0], m[1], m[2]};
  if (chain.pivot_support) v.push_back(x.phi0);
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    ForEachBlock(chain.joints[k], [&](size_t i, CoordinateKind kind, int a, int) {
      if (stops[k][i]) return;
      if (kind == CoordinateKind::kRotation) {
        v.insert(v.end(), 3, kChartOffset);
      } else {
        v.push_back(x.joint[k][a] / (kind == CoordinateKind::kSlide ? chain.L : 1.0));
      }
    });
  }
  return v;
}

void Unpack(const Chain& chain, const StopSet& stops, const gsl_vector* v, const Coordinates& base,
            Coordinates* x) {
  size_t i = 0;
  auto next = [&]() { return gsl_vector_get(v, i++); };
  for (int a = 0; a < 3; ++a) x->n0[a] = next() * chain.S;
  for (int a = 0; a < 3; ++a) x->m0[a] = next() * chain.S * chain.L;
  if (chain.pivot_support) x->phi0 = next();
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    ForEachBlock(chain.joints[k], [&](size_t b, CoordinateKind kind, int a, int) {
      if (stops[k][b]) return;
      if (kind == CoordinateKind::kRotation) {
        double omega[3], dq[4], q[4];
        for (double& w : omega) w = next() - kChartOffset;
        QuatExp(omega, dq);
        QuatMul(dq, &base.joint[k][a], q);
        QuatNormalize(q, &x->joint[k][a]);
      } else {
        x->joint[k][a] = next() * (kind == CoordinateKind::kSlide ? chain.L : 1.0);
      }
    });
  }
}

double MaxNorm(const std::vector<double>& e) {
  double r = 0;
  for (double v : e) r = std::max(r, std::abs(v));
  return r;
}

// ---------------------------------------------------------------- root finding

struct RootContext {
  const Chain* chain;
  const StopSet* stops;
  Coordinates base;  // the start of the solve: the chart of the rotation blocks
  Coordinates x;     // the coordinates held fixed, overwritten with the unknowns at each call
  OdeWorkspace* ws;
  Shot shot;
};

int RootFunction(const gsl_vector* v, void* params, gsl_vector* f) {
  auto& ctx = *static_cast<RootContext*>(params);
  Unpack(*ctx.chain, *ctx.stops, v, ctx.base, &ctx.x);
  if (!ShootChain(*ctx.chain, ctx.x, ctx.ws, &ctx.shot)) return GSL_EBADFUNC;
  const std::vector<double> e = Equations(*ctx.chain, *ctx.stops, ctx.x, ctx.shot);
  for (size_t i = 0; i < e.size(); ++i) {
    if (!std::isfinite(e[i])) return GSL_EBADFUNC;
    gsl_vector_set(f, i, e[i]);
  }
  return GSL_SUCCESS;
}

struct RootOutcome {
  bool converged = false;
  int iterations = 0;
  std::string message;
};

using SolverPtr = std::unique_ptr<gsl_multiroot_fsolver, void (*)(gsl_multiroot_fsolver*)>;
using VectorPtr = std::unique_ptr<gsl_vector, void (*)(gsl_vector*)>;

// Solves the equations for the unknowns of `stops`, starting from and writing to *x.
RootOutcome SolveRoots(const Chain& chain, const StopSet& stops, const ShootingOptions& options,
                       OdeWorkspace* ws, Coordinates* x) {
  RootOutcome out;
  const std::vector<double> x0 = Pack(chain, stops, *x);
  const size_t n = x0.size();
  RootContext ctx{&chain, &stops, *x, *x, ws, Shot{}};
  gsl_multiroot_function fn{RootFunction, n, &ctx};
  SolverPtr solver(gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, n),
                   gsl_multiroot_fsolver_free);
  VectorPtr v(gsl_vector_alloc(n), gsl_vector_free);
  for (size_t i = 0; i < n; ++i) gsl_vector_set(v.get(), i, x0[i]);
  if (gsl_multiroot_fsolver_set(solver.get(), &fn, v.get()) != GSL_SUCCESS) {
    out.message = "the shot from the initial guess failed";
    return out;
  }
  for (;; ++out.iterations) {
    const double residual = std::max(gsl_vector_max(solver->f), -gsl_vector_min(solver->f));
    if (residual < options.root_tolerance) {
      out.converged = true;
      break;
    }
    if (out.iterations >= options.max_iterations) {
      out.message = "no convergence in max_iterations";
      break;
    }
    const int status = gsl_multiroot_fsolver_iterate(solver.get());
    if (status != GSL_SUCCESS) {
      out.message = std::string("root finder: ") + gsl_strerror(status);
      break;
    }
  }
  Unpack(chain, stops, solver->x, ctx.base, x);
  return out;
}

// Updates the stop set from the solution *x: holds a scalar coordinate beyond a bound of its
// model at that bound (33), and releases a held one whose stop would pull (its generalised force
// of (E) pointing inward). True if it changed.
bool UpdateStops(const Chain& chain, OdeWorkspace* ws, StopSet* stops, Coordinates* x) {
  Shot shot;
  if (!ShootChain(chain, *x, ws, &shot)) return false;
  bool changed = false;
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    const JointModel& model = *chain.joints[k].model;
    ForEachBlock(chain.joints[k], [&](size_t i, CoordinateKind kind, int a, int t) {
      if (kind == CoordinateKind::kRotation) return;  // bounds apply to scalar kinds only
      const double lo = model.LowerBound(int(i)), hi = model.UpperBound(int(i));
      double& xi = x->joint[k][a];
      std::vector<bool>::reference held = (*stops)[k][i];
      if (!held && xi > hi + kStopSlack * std::abs(hi)) {
        xi = hi;
        held = changed = true;
      } else if (!held && xi < lo - kStopSlack * std::abs(lo)) {
        xi = lo;
        held = changed = true;
      } else if (held) {
        // Held at the bound it equals; the reaction must push outward: the generalised force
        // beyond the spring's is >= 0 at the upper bound, <= 0 at the lower.
        const double side = xi == hi ? 1.0 : -1.0;
        if (shot.joint_force[k][t] * side < 0) {
          held = false;
          changed = true;
        }
      }
    });
  }
  return changed;
}

// Every scalar block free.
StopSet NoStops(const Chain& chain) {
  StopSet stops;
  for (const JointData& joint : chain.joints) stops.emplace_back(joint.kinds.size(), false);
  return stops;
}

// One load level: solve with every stop inactive (33), then hold the slides that went beyond
// their bound at the bound, release held ones whose reaction pulls, and solve again.
RootOutcome SolveWithStops(const Chain& chain, const ShootingOptions& options, OdeWorkspace* ws,
                           Coordinates* x, StopSet* stops) {
  *stops = NoStops(chain);
  RootOutcome total;
  for (size_t pass = 0; pass <= chain.joints.size() + 1; ++pass) {
    const RootOutcome o = SolveRoots(chain, *stops, options, ws, x);
    total.iterations += o.iterations;
    total.converged = o.converged;
    total.message = o.message;
    if (!o.converged || !UpdateStops(chain, ws, stops, x)) return total;
  }
  total.converged = false;
  total.message = "the set of active stops did not settle";
  return total;
}

// ---------------------------------------------------------------- initial guess

// m(0): moment about the origin of the loads on the undeformed reference chain (midpoint rule
// along curved beams; exact for straight ones).
Vec3 DeterminateBaseMoment(const Chain& chain) {
  Vec3 r = Vec3::Zero(), m0 = Vec3::Zero();
  Mat3 R = chain.R_ref0;
  for (size_t k = 0; k < chain.beams.size(); ++k) {
    const BeamOde& beam = chain.beams[k];
    const double h = beam.length / kGuessSubsteps;
    for (int i = 0; i < kGuessSubsteps; ++i) {
      const Vec3 dr = h * (R * ExpSO3((i + 0.5) * h * beam.u0_mat)).col(2);
      m0 += (r + 0.5 * dr).cross(beam.ForceAt((i + 0.5) * h)) * h;
      r += dr;
    }
    R = R * ExpSO3(beam.length * beam.u0_mat);
    m0 += r.cross(chain.tip_force_W[k]) + chain.tip_moment_W[k];
    if (k + 1 < chain.beams.size()) {  // the child's reference frame (ChildFrame at rest)
      const JointData& joint = chain.joints[k + chain.Offset()];
      double q_P[4], q_C[4], r_C[3];
      QuatToArray(Quat(R), q_P);
      joint.model->ChildFrame(r.data(), q_P, joint.zero.data(), r_C, q_C);
      r = Vec3(r_C[0], r_C[1], r_C[2]);
      R = Quat(q_C[0], q_C[1], q_C[2], q_C[3]).normalized().toRotationMatrix();
    }
  }
  return m0;
}

Vec3 TotalForce(const Chain& chain) {
  Vec3 n0 = Vec3::Zero();
  for (size_t k = 0; k < chain.beams.size(); ++k)
    n0 += chain.tip_force_W[k] + chain.beams[k].f_W * chain.beams[k].length;
  return n0;
}

// Whether a guess gives the coordinates of every joint: ambient coordinates of the right sizes,
// or (the joints' blocks named "angle" and "slide") joint_angles and joint_slides.
bool GuessFits(const Chain& chain, const ShootingResult& guess) {
  const size_t nj = chain.joints.size() - chain.Offset();
  if (guess.joint_coordinates.size() == nj) {
    for (size_t k = 0; k < nj; ++k)
      if (guess.joint_coordinates[k].size() != chain.joints[k + chain.Offset()].zero.size())
        return false;
    return true;
  }
  return guess.joint_angles.size() == nj && guess.joint_slides.size() == nj;
}

Coordinates InitialGuess(const Chain& chain, const ShootingResult* guess) {
  Coordinates x;
  const size_t o = chain.Offset(), nj = chain.joints.size() - o;
  for (const JointData& joint : chain.joints) x.joint.push_back(joint.zero);
  x.m0 = DeterminateBaseMoment(chain);
  if (guess != nullptr && GuessFits(chain, *guess)) {
    x.m0 = guess->base_moment_W;
    x.phi0 = guess->support_angle;
    if (o == 1 && guess->support_coordinates.size() == chain.joints[0].zero.size())
      x.joint[0] = guess->support_coordinates;
    if (guess->joint_coordinates.size() == nj) {
      for (size_t k = 0; k < nj; ++k) x.joint[k + o] = guess->joint_coordinates[k];
    } else {
      for (size_t k = 0; k < nj; ++k) {
        ForEachBlock(chain.joints[k + o], [&](size_t i, CoordinateKind, int a, int) {
          const std::string name = chain.joints[k + o].model->CoordinateName(int(i));
          if (name == "angle") x.joint[k + o][a] = guess->joint_angles[k];
          if (name == "slide") x.joint[k + o][a] = guess->joint_slides[k];
        });
      }
    }
  }
  if (chain.pivot_support) x.m0 -= chain.u0_W.dot(x.m0) * chain.u0_W;  // (9)
  return x;
}

ShootingResult Failure(const std::string& message) {
  ShootingResult result;
  result.message = message;
  return result;
}

void FillResult(const Chain& chain, const Coordinates& x, const StopSet& stops,
                const RootOutcome& outcome, OdeWorkspace* ws, ShootingResult* result) {
  result->converged = outcome.converged;
  result->message = outcome.converged ? "converged" : outcome.message;
  const size_t o = chain.Offset(), nj = chain.joints.size() - o;
  result->joint_coordinates.assign(x.joint.begin() + o, x.joint.end());
  result->joint_angles.assign(nj, 0.0);
  result->joint_slides.assign(nj, 0.0);
  result->joint_states.clear();
  if (o == 1) {
    result->support_coordinates = x.joint[0];
    result->support_state = chain.joints[0].model->State(x.joint[0].data());
  }
  for (size_t k = 0; k < nj; ++k) {
    result->joint_states.push_back(chain.joints[k + o].model->State(x.joint[k + o].data()));
    for (const NamedValue& v : result->joint_states[k]) {
      if (v.name == "angle") result->joint_angles[k] = v.value;
      if (v.name == "slide") result->joint_slides[k] = v.value;
    }
  }
  result->support_angle = x.phi0;
  result->base_force_W = x.n0;
  result->base_moment_W = x.m0;
  Shot shot;
  if (!ShootChain(chain, x, ws, &shot)) {
    result->converged = false;
    result->message = "the final shot failed";
    return;
  }
  result->beams = shot.poses;
  result->residual = MaxNorm(Equations(chain, stops, x, shot));
}

// ---------------------------------------------------------------- continuation

// Continuation state: the last converged fraction t of the load (lambda = load_factor t).
struct Path {
  double t = 0;
  bool started = false;  // false until a level converged
  Coordinates x;
};

// One solve at one load level.
struct Attempt {
  Chain chain;
  Coordinates x;
  StopSet stops;
  RootOutcome outcome;
};

// Guess at a new level: the initial guess before any level converged, else the last converged
// state with m(0) scaled by the load ratio (loads scaled, geometry kept).
Coordinates Predict(const Chain& chain, const Path& path, double t,
                    const ShootingResult* initial_guess) {
  Coordinates x = path.started ? path.x : InitialGuess(chain, initial_guess);
  if (path.started) x.m0 *= t / path.t;
  x.n0 = TotalForce(chain);  // n(0) is statically determinate under dead loads
  return x;
}

// Advances the path to the load fraction t_target. A level that fails is retried from the last
// converged one with half the increment, at most kMaxHalvings times.
Attempt Continue(const Scene& scene, const ShootingOptions& options,
                 const ShootingResult* initial_guess, double t_target, OdeWorkspace* ws, Path* path,
                 int* iterations) {
  Attempt a;
  double dt = t_target - path->t;
  int halvings = 0;
  while (path->t < t_target) {
    const double t = std::min(path->t + dt, t_target);
    std::string error;
    a.chain = Chain{};
    BuildChain(scene, options.load_factor * t, &a.chain, &error);  // succeeded at full load
    a.x = Predict(a.chain, *path, t, initial_guess);
    a.outcome = SolveWithStops(a.chain, options, ws, &a.x, &a.stops);
    *iterations += a.outcome.iterations;
    if (a.outcome.converged) {
      *path = Path{t, true, a.x};
    } else if (++halvings <= kMaxHalvings) {
      dt *= 0.5;
    } else {
      a.outcome.message += " (at load factor " + std::to_string(options.load_factor * t) + ")";
      return a;
    }
  }
  return a;
}

}  // namespace

bool ShootingOptions::IsValid(std::string* error) const {
  if (!(ode_tolerance > 0) || !(root_tolerance > 0)) {
    *error = "ode_tolerance and root_tolerance must be > 0";
  } else if (max_iterations <= 0 || continuation_steps <= 0) {
    *error = "max_iterations and continuation_steps must be > 0";
  } else if (!std::isfinite(load_factor)) {
    *error = "load_factor must be finite";
  } else {
    return true;
  }
  return false;
}

std::string ShootingResult::BriefReport() const {
  std::ostringstream os;
  os << "shooting: " << (converged ? "converged" : "FAILED (" + message + ")") << ", " << iterations
     << " iterations, residual " << residual;
  return os.str();
}

ShootingResult SolveByShooting(const Scene& scene, const ShootingOptions& options,
                               const ShootingResult* initial_guess) {
  std::string error;
  if (!options.IsValid(&error)) return Failure("options: " + error);
  Chain chain;
  if (!BuildChain(scene, options.load_factor, &chain, &error)) return Failure(error);
  const ScopedGslErrorsOff gsl_errors_off;
  OdeWorkspace ws(options.ode_tolerance, chain.L, chain.S);
  Path path;
  Attempt last;
  int iterations = 0;
  const int steps = options.continuation_steps;
  for (int step = 1; step <= steps; ++step) {  // continuation in the load factor
    last = Continue(scene, options, initial_guess, static_cast<double>(step) / steps, &ws, &path,
                    &iterations);
    if (!last.outcome.converged) break;
  }
  ShootingResult result;
  FillResult(last.chain, last.x, last.stops, last.outcome, &ws, &result);
  result.iterations = iterations;
  return result;
}

}  // namespace jb
