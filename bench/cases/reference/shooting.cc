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
// that is not the last acts on the parent side of joint k, at r_k(l_k), so n and m jump there:
//   n_k(l_k) = n_{k+1}(0) + F_k,  m_k(l_k) = m_{k+1}(0) + M_k (+ the slide term below).
//
// Joint k in reduced coordinates (docs/design.md), parent end (r_P, R_P), child start (r_C, R_C):
//   R_C = R_P Rot(e_a, phi) R_PC (13),  r_C = r_P + delta c (30),
// with c = slide_axis (space-fixed, the report) or c = R_P R_Pref^T slide_axis (convected:
// R_Pref is the parent's end frame in the reference configuration, where c = slide_axis).
// Stationarity of J + Q - L (29): hold every strain fixed and vary one joint coordinate or the
// parent's end pose. Everything beyond the joint then moves rigidly, J does not change, and the
// work of the dead loads beyond the joint is dL = n_C(0).dr_C + m_C(0).dtheta_C, dtheta_C the
// spin of the child's start frame about r_C. Hence:
//  * phi: dr_C = 0, dtheta_C = a dphi with a = R_P e_a (the shared director (13)):
//      a . m_C(0) = dQ/dphi = kappa sin(phi) (cosine law Q = kappa (1 - cos phi), which is (25)
//      with A_2 = -B_2 in the reference) or kappa phi (linear law).
//    Example: links along +x, axis +z, child of length l2 under a tip force (0, -F, 0):
//    a . m_C(0) = ((l2 cos phi, l2 sin phi, 0) x (0, -F, 0)).z = -F l2 cos phi, so
//    kappa sin phi = -F l2 cos phi: a downward load gives phi < 0.
//  * delta: dr_C = c ddelta, dtheta_C = 0:  c . n_C(0) = dQ/ddelta = kappa_slide delta (31).
//    An active stop (33) replaces this equation by delta = +-B; the stop's reaction is the
//    missing force along c, admissible while (c . n_C(0) - kappa_slide delta) delta >= 0.
//  * parent's end translation dr_P: dr_C = dr_P, so n_P(l) = n_C(0) + F_k (12), (30), (35).
//  * parent's end spin dtheta_P about r_P: dtheta_C = dtheta_P, and
//      - space-fixed c: r_C does not move, so m_P(l) = m_C(0) + M_k: the report's moment
//        continuity (30); the moment delta c x n_C of the offset is taken by the guide, which is
//        fixed in space (hence the report's "first approximation");
//      - convected c: dr_C = dtheta_P x (delta c), so m_P(l) = m_C(0) + delta c x n_C(0) + M_k,
//        the moment about r_P, as across a rigid offset.
// Pivot support (9): R(0) = R_ref Rot(e_j0, phi0) with R_ref e_j0 = +-u0; phi0 spins the whole
// chain about u0 through the origin, so u0 . m(0) = 0.
//
// Unknowns: n(0), m(0), [phi0], then per joint [phi], [delta] (a slide held at its stop is no
// unknown). Equations: n(l) - F and m(l) - M at the last beam's end (10), [u0 . m(0)] (9), per
// joint [a . m_C - dQ/dphi], [c . n_C - kappa_slide delta]. Everything is made dimensionless
// with the chain's length L and a load scale S: forces / S, moments / (S L), slides / L.
#include "bench/cases/reference/shooting.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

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
  Vec3 C_inv, D_inv;  // 1 / diag(GA1, GA2, EA), 1 / diag(EI1, EI2, GJ)
  Vec3 u0_mat;        // reference curvature, material
  Vec3 f_W;           // distributed dead force per unit length
};

// A joint of a built-in type (rigid, pivot, prismatic, cylindrical), from its scene keys.
struct JointData {
  bool has_angle = false, has_slide = false;
  int axis_index = 2;  // the shared director (13), 0-based
  PivotLaw law = PivotLaw::kCosine;
  double kappa = 0;                                        // pivot spring (14)
  double kappa_slide = 0;                                  // slide spring (31)
  double bound = std::numeric_limits<double>::infinity();  // stop (33)
  bool convected = false;
  Mat3 R_PC;
  Vec3 c_ref_W = Vec3::UnitX();  // slide axis in the reference configuration (unit)
  Vec3 c_mat = Vec3::UnitX();    // convected axis in the parent's end frame: R_Pref^T c_ref_W
};

// The scene, prepared for shooting at one load level.
struct Chain {
  std::vector<BeamOde> beams;
  std::vector<Vec3> tip_force_W, tip_moment_W;  // per beam, scaled by lambda
  std::vector<JointData> joints;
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
  std::vector<double> phi, delta;  // per joint
};

// Which slides are held at their stop (then no unknown, no equation).
using StopSet = std::vector<bool>;

struct BeamState {
  Vec3 r, n, m;
  Mat3 R;
};

// One integration of the whole chain from s = 0.
struct Shot {
  std::vector<ShootingBeamResult> poses;
  Vec3 n_end, m_end;                            // at the last beam's end
  std::vector<double> axis_moment, axis_force;  // a . m_C(0), c . n_C(0) per joint
};

// ---------------------------------------------------------------- the ODE (6)-(7)

int BeamRhs(double /*s*/, const double y[], double dyds[], void* params) {
  const BeamOde& beam = *static_cast<const BeamOde*>(params);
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
    dyds[7 + i] = -beam.f_W[i];  // (7)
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
    const Vec3 value = lambda * load.value_W;
    if (load.type == LoadType::kTipForce) chain->tip_force_W[load.beam] += value;
    if (load.type == LoadType::kTipMoment) chain->tip_moment_W[load.beam] += value;
    if (load.type == LoadType::kDistributedForce) chain->beams[load.beam].f_W += value;
  }
  return true;
}

// Joints, with the reference end frames needed by convected slide axes.
bool PrepareJoints(const Scene& scene, Chain* chain, std::string* error) {
  Mat3 R_start = chain->R_ref0;
  for (size_t k = 0; k + 1 < scene.beams.size(); ++k) {
    const BeamOde& beam = chain->beams[k];
    const Mat3 R_end = R_start * ExpSO3(beam.length * beam.u0_mat);
    const JointSpec& spec = scene.joints[k];
    JointData joint;
    joint.R_PC = scene.beams[k + 1].rotation;
    joint.has_angle = spec.type == "pivot" || spec.type == "cylindrical";
    joint.has_slide = spec.type == "prismatic" || spec.type == "cylindrical";
    if (!joint.has_angle && !joint.has_slide && spec.type != "rigid") {
      *error = "joint " + std::to_string(k) + ": a " + spec.type +
               " joint is not supported by the shooting reference (rigid, pivot, prismatic and "
               "cylindrical joints only)";
      return false;
    }
    if (joint.has_slide) {
      const bool cylindrical = spec.type == "cylindrical";
      const Vec3 c = spec.Vector(cylindrical ? "slide_axis" : "axis");
      joint.kappa_slide = spec.Number(cylindrical ? "kappa_slide" : "kappa");
      joint.bound = spec.Number("bound");
      joint.convected = spec.Flag("convected");
      if (c.norm() == 0 || !(joint.bound >= 0) || !(joint.kappa_slide >= 0)) {
        *error = "joint " + std::to_string(k) + ": bad slide axis, bound or kappa_slide";
        return false;
      }
      joint.c_ref_W = c.normalized();
      joint.c_mat = R_end.transpose() * joint.c_ref_W;
    }
    if (joint.has_angle) {
      joint.axis_index = spec.Director("axis");
      joint.kappa = spec.Number("kappa");
      joint.law = spec.Law("law");
      if (joint.axis_index < 0 || joint.axis_index > 2 || !(joint.kappa >= 0)) {
        *error = "joint " + std::to_string(k) + ": bad pivot axis index or kappa";
        return false;
      }
    }
    chain->joints.push_back(joint);
    R_start = R_end * joint.R_PC;
  }
  return true;
}

bool PrepareSupport(const Scene& scene, Chain* chain, std::string* error) {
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
         chain->beams[k].f_W.norm() * chain->beams[k].length;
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

// Child's start state from the parent's end state across joint k (see the derivation above).
BeamState CrossJoint(const Chain& chain, size_t k, const Coordinates& x, const BeamState& end,
                     Shot* shot) {
  const JointData& joint = chain.joints[k];
  const double phi = joint.has_angle ? x.phi[k] : 0.0;
  const double delta = joint.has_slide ? x.delta[k] : 0.0;
  const Vec3 c_W = joint.convected ? Vec3(end.R * joint.c_mat) : joint.c_ref_W;
  BeamState child;
  child.n = end.n - chain.tip_force_W[k];  // (12), (30), (35) with the parent's tip force
  child.m = end.m - chain.tip_moment_W[k];
  if (joint.has_slide && joint.convected) child.m -= delta * c_W.cross(child.n);
  child.r = end.r + delta * c_W;
  const Mat3 R_joint = joint.has_angle ? RotAbout(joint.axis_index, phi) : Mat3::Identity();
  child.R = end.R * R_joint * joint.R_PC;  // (13), (30)
  shot->axis_moment[k] = end.R.col(joint.axis_index).dot(child.m);
  shot->axis_force[k] = c_W.dot(child.n);
  return child;
}

bool ShootChain(const Chain& chain, const Coordinates& x, OdeWorkspace* ws, Shot* shot) {
  const size_t nb = chain.beams.size();
  shot->poses.assign(nb, ShootingBeamResult{});
  shot->axis_moment.assign(chain.joints.size(), 0.0);
  shot->axis_force.assign(chain.joints.size(), 0.0);
  BeamState state{Vec3::Zero(), x.n0, x.m0, StartFrame(chain, x.phi0)};
  for (size_t k = 0; k < nb; ++k) {
    shot->poses[k].start_position_W = state.r;
    shot->poses[k].start_R_W = state.R;
    if (!IntegrateBeam(chain.beams[k], &state, ws)) return false;
    shot->poses[k].tip_position_W = state.r;
    shot->poses[k].tip_R_W = state.R;
    if (k + 1 < nb) state = CrossJoint(chain, k, x, state, shot);
  }
  shot->n_end = state.n;
  shot->m_end = state.m;
  return true;
}

double PivotLawDerivative(const JointData& joint, double phi) {
  return joint.law == PivotLaw::kCosine ? joint.kappa * std::sin(phi) : joint.kappa * phi;
}

// The dimensionless equations (see the top of the file).
std::vector<double> Equations(const Chain& chain, const StopSet& stops, const Coordinates& x,
                              const Shot& shot) {
  const Vec3 dn = (shot.n_end - chain.tip_force_W.back()) / chain.S;               // (10)
  const Vec3 dm = (shot.m_end - chain.tip_moment_W.back()) / (chain.S * chain.L);  // (10)
  std::vector<double> e = {dn[0], dn[1], dn[2], dm[0], dm[1], dm[2]};
  if (chain.pivot_support) e.push_back(chain.u0_W.dot(x.m0) / (chain.S * chain.L));  // (9)
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    const JointData& joint = chain.joints[k];
    if (joint.has_angle) {  // (14)
      e.push_back((shot.axis_moment[k] - PivotLawDerivative(joint, x.phi[k])) /
                  (chain.S * chain.L));
    }
    if (joint.has_slide && !stops[k])  // (31)
      e.push_back((shot.axis_force[k] - joint.kappa_slide * x.delta[k]) / chain.S);
  }
  return e;
}

// ---------------------------------------------------------------- unknowns <-> coordinates

std::vector<double> Pack(const Chain& chain, const StopSet& stops, const Coordinates& x) {
  const Vec3 n = x.n0 / chain.S, m = x.m0 / (chain.S * chain.L);
  std::vector<double> v = {n[0], n[1], n[2], m[0], m[1], m[2]};
  if (chain.pivot_support) v.push_back(x.phi0);
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    if (chain.joints[k].has_angle) v.push_back(x.phi[k]);
    if (chain.joints[k].has_slide && !stops[k]) v.push_back(x.delta[k] / chain.L);
  }
  return v;
}

void Unpack(const Chain& chain, const StopSet& stops, const gsl_vector* v, Coordinates* x) {
  size_t i = 0;
  auto next = [&]() { return gsl_vector_get(v, i++); };
  for (int a = 0; a < 3; ++a) x->n0[a] = next() * chain.S;
  for (int a = 0; a < 3; ++a) x->m0[a] = next() * chain.S * chain.L;
  if (chain.pivot_support) x->phi0 = next();
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    if (chain.joints[k].has_angle) x->phi[k] = next();
    if (chain.joints[k].has_slide && !stops[k]) x->delta[k] = next() * chain.L;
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
  Coordinates x;  // the coordinates held fixed, overwritten with the unknowns at each call
  OdeWorkspace* ws;
  Shot shot;
};

int RootFunction(const gsl_vector* v, void* params, gsl_vector* f) {
  auto& ctx = *static_cast<RootContext*>(params);
  Unpack(*ctx.chain, *ctx.stops, v, &ctx.x);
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
  RootContext ctx{&chain, &stops, *x, ws, Shot{}};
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
  Unpack(chain, stops, solver->x, x);
  return out;
}

// Updates the stop set from the solution *x: holds a slide beyond its bound at the bound, and
// releases a held slide whose stop would pull (wrong-signed reaction). True if it changed.
bool UpdateStops(const Chain& chain, OdeWorkspace* ws, StopSet* stops, Coordinates* x) {
  Shot shot;
  if (!ShootChain(chain, *x, ws, &shot)) return false;
  bool changed = false;
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    const JointData& joint = chain.joints[k];
    if (!joint.has_slide) continue;
    double& delta = x->delta[k];
    if (!(*stops)[k] && std::abs(delta) > joint.bound * (1 + kStopSlack)) {  // (33)
      delta = std::copysign(joint.bound, delta);
      (*stops)[k] = changed = true;
    } else if ((*stops)[k] && (shot.axis_force[k] - joint.kappa_slide * delta) * delta < 0) {
      (*stops)[k] = false;
      changed = true;
    }
  }
  return changed;
}

// One load level: solve with every stop inactive (33), then hold the slides that went beyond
// their bound at the bound, release held ones whose reaction pulls, and solve again.
RootOutcome SolveWithStops(const Chain& chain, const ShootingOptions& options, OdeWorkspace* ws,
                           Coordinates* x, StopSet* stops) {
  stops->assign(chain.joints.size(), false);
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
      m0 += (r + 0.5 * dr).cross(beam.f_W) * h;
      r += dr;
    }
    R = R * ExpSO3(beam.length * beam.u0_mat);
    m0 += r.cross(chain.tip_force_W[k]) + chain.tip_moment_W[k];
    if (k + 1 < chain.beams.size()) R = R * chain.joints[k].R_PC;
  }
  return m0;
}

Vec3 TotalForce(const Chain& chain) {
  Vec3 n0 = Vec3::Zero();
  for (size_t k = 0; k < chain.beams.size(); ++k)
    n0 += chain.tip_force_W[k] + chain.beams[k].f_W * chain.beams[k].length;
  return n0;
}

Coordinates InitialGuess(const Chain& chain, const ShootingResult* guess) {
  Coordinates x;
  const size_t nj = chain.joints.size();
  x.phi.assign(nj, 0.0);
  x.delta.assign(nj, 0.0);
  x.m0 = DeterminateBaseMoment(chain);
  if (guess != nullptr && guess->joint_angles.size() == nj && guess->joint_slides.size() == nj) {
    x.m0 = guess->base_moment_W;
    x.phi0 = guess->support_angle;
    x.phi = guess->joint_angles;
    x.delta = guess->joint_slides;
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
  result->joint_angles = x.phi;
  result->joint_slides = x.delta;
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
