// SPDX-License-Identifier: MIT
#include "models/terms.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/dynamic_autodiff_cost_function.h>

#include <stdexcept>

#include "models/lanes.h"

namespace jb {
namespace {

enum class Form { kPotential, kSquares };

// Interior element: blocks r_n, q_n, r_{n+1}, q_{n+1}.
struct InteriorElement {
  ElementData data;
  Form form;
  template <typename T>
  bool operator()(const T* r0, const T* q0, const T* r1, const T* q1, T* out) const {
    if (form == Form::kPotential)
      out[0] = ElementPotential(data, r0, q0, r1, q1);
    else
      ElementSquares(data, r0, q0, r1, q1, out);
    return true;
  }
};

// Terms that involve the support or a joint (block orders in models/problem.h, Term).
struct BoundaryTerm {
  const Problem* problem;
  const Term* term;
  Form form;

  template <typename T>
  void StartFrame(T const* const* p, int* next, T* r0, T* q0) const {
    if (term->beam == 0 && problem->support().joint) {
      const SupportModel& s = problem->support();
      T coords[kMaxJointAmbient];
      GatherCoordinates(*s.joint, p, coords);
      s.JointFrame(coords, r0, q0);
      *next = s.joint->NumCoordinates();
      return;
    }
    if (term->beam == 0) {
      const SupportModel& s = problem->support();
      const T* phi = s.type == SupportType::kPivot ? p[(*next)++] : nullptr;
      s.Frame(phi, r0, q0);
      return;
    }
    const JointModel& j = problem->joint(term->joint);
    T qP[4], coords[kMaxJointAmbient];
    QuatNormalize(p[1], qP);
    GatherCoordinates(j, p + 2, coords);
    j.ChildFrame(p[0], qP, coords, r0, q0);
    *next = 2 + j.NumCoordinates();
  }

  template <typename T>
  bool operator()(T const* const* p, T* out) const {
    if (term->kind == TermKind::kElement) {
      T r0[3], q0[4];
      int next = 0;
      StartFrame(p, &next, r0, q0);
      if (form == Form::kPotential)
        out[0] = ElementPotential(term->data, r0, q0, p[next], p[next + 1]);
      else
        ElementSquares(term->data, r0, q0, p[next], p[next + 1], out);
      return true;
    }
    if (term->kind == TermKind::kSupport && problem->support().joint) {  // a ground joint
      const SupportModel& s = problem->support();
      T qP[4], coords[kMaxJointAmbient];
      qP[0] = T(s.q_ref.w()), qP[1] = T(s.q_ref.x()), qP[2] = T(s.q_ref.y()),
      qP[3] = T(s.q_ref.z());
      GatherCoordinates(*s.joint, p, coords);
      if (form == Form::kPotential)
        out[0] = s.joint->Potential(qP, coords, term->load);
      else
        s.joint->Squares(qP, coords, term->load, out);
      return true;
    }
    if (term->kind == TermKind::kSupport) {  // -M . u_0 phi_0; no squares (see MakeSquaresCost)
      const Vec3& u = problem->support().u0_W;
      out[0] = -T(term->load.M_W.dot(u)) * p[0][0];
      return true;
    }
    const JointModel& j = problem->joint(term->joint);
    T qP[4], coords[kMaxJointAmbient];
    QuatNormalize(p[0], qP);
    GatherCoordinates(j, p + 1, coords);
    if (form == Form::kPotential)
      out[0] = j.Potential(qP, coords, term->load);
    else
      j.Squares(qP, coords, term->load, out);
    return true;
  }
};

template <int kResiduals>
std::unique_ptr<ceres::CostFunction> Interior(const ElementData& d, Form form) {
  return std::make_unique<ceres::AutoDiffCostFunction<InteriorElement, kResiduals, 3, 4, 3, 4>>(
      new InteriorElement{d, form});
}

int NumSquares(const Problem& problem, const Term& t) {
  if (t.kind == TermKind::kElement) return NumElementSquares(t.data);
  if (t.kind == TermKind::kJoint) return problem.joint(t.joint).NumSquares();
  if (t.kind == TermKind::kSupport && problem.support().joint)
    return problem.support().joint->NumSquares();
  return 0;
}

std::unique_ptr<ceres::CostFunction> Boundary(const Problem& problem, const Term& t, Form form) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<BoundaryTerm, kJetStride>(
      new BoundaryTerm{&problem, &t, form});
  for (int b : t.blocks) cost->AddParameterBlock(problem.blocks()[b].size);
  cost->SetNumResiduals(form == Form::kPotential ? 1 : NumSquares(problem, t));
  return std::unique_ptr<ceres::CostFunction>(cost);
}

std::string TermName(const Problem& problem, const Term& t) {
  if (t.kind == TermKind::kSupport)
    return problem.support().joint ? "the support" : "the pivot support";
  return "joint " + std::to_string(t.joint + 1);
}

}  // namespace

// The most blocks of a term: r_N, q_N, a joint's coordinate blocks, r_1, q_1.
constexpr size_t kMaxTermBlocks = 8;

double TermPotential(const Problem& problem, const Term& t, const VecX& x) {
  const double* p[kMaxTermBlocks];
  if (t.blocks.size() > kMaxTermBlocks) throw std::logic_error("TermPotential: too many blocks");
  for (size_t i = 0; i < t.blocks.size(); ++i)
    p[i] = x.data() + problem.blocks()[t.blocks[i]].offset;
  double out = 0;
  if (IsInteriorElement(t))
    out = ElementPotential(t.data, p[0], p[1], p[2], p[3]);
  else
    BoundaryTerm{&problem, &t, Form::kPotential}(p, &out);
  return out;
}

bool GatherFourElements(const Problem& problem, const VecX& x, size_t t, FourElements* out) {
  const auto& terms = problem.terms();
  const auto& blocks = problem.blocks();
  if (!problem.lane_group(t)) return false;
  for (int k = 0; k < kLanes; ++k) {
    const Term& term = terms[t + k];
    const int* b = term.blocks.data();
    out->d[k] = &term.data;
    out->r0[k] = x.data() + blocks[b[0]].offset;
    out->q0[k] = x.data() + blocks[b[1]].offset;
    out->r1[k] = x.data() + blocks[b[2]].offset;
    out->q1[k] = x.data() + blocks[b[3]].offset;
  }
  return true;
}

double ChainPotential(const Problem& problem, const VecX& x) {
  const auto& terms = problem.terms();
  double e = 0;
  for (size_t t = 0; t < terms.size();) {
    // Four interior elements at once where they share the lanes (Problem::lane_group).
    FourElements f;
    double e4[kLanes];
    if (GatherFourElements(problem, x, t, &f) &&
        ElementPotential4(f.d, f.r0, f.q0, f.r1, f.q1, e4)) {
      for (int k = 0; k < kLanes; ++k) e += e4[k];
      t += kLanes;
      continue;
    }
    e += TermPotential(problem, terms[t], x);
    ++t;
  }
  return e;
}

std::unique_ptr<ceres::CostFunction> MakePotentialCost(const Problem& problem, const Term& t) {
  if (IsInteriorElement(t)) return Interior<1>(t.data, Form::kPotential);
  return Boundary(problem, t, Form::kPotential);
}

bool HasSquaresForm(const Problem& problem, std::string* why) {
  for (const Term& t : problem.terms()) {
    std::string reason;
    if (t.kind == TermKind::kJoint && !problem.joint(t.joint).SquaresSupported(t.load, &reason)) {
      if (why) *why = TermName(problem, t) + ": " + reason;
      return false;
    }
    if (t.kind == TermKind::kSupport && problem.support().joint &&
        !problem.support().joint->SquaresSupported(t.load, &reason)) {
      if (why) *why = TermName(problem, t) + ": " + reason;
      return false;
    }
    if (t.kind == TermKind::kSupport && !problem.support().joint &&
        std::abs(t.load.M_W.dot(problem.support().u0_W)) > 0) {
      if (why)
        *why = TermName(problem, t) +
               ": an end moment about the support's free axis has no equilibrium (the potential "
               "-M phi_0 is unbounded below)";
      return false;
    }
  }
  return true;
}

std::unique_ptr<ceres::CostFunction> MakeSquaresCost(const Problem& problem, const Term& t) {
  std::string why;
  if (t.kind == TermKind::kSupport && problem.support().joint) {
    if (!problem.support().joint->SquaresSupported(t.load, &why))
      throw std::invalid_argument(TermName(problem, t) + ": " + why);
    return Boundary(problem, t, Form::kSquares);
  }
  if (t.kind == TermKind::kSupport) {
    if (std::abs(t.load.M_W.dot(problem.support().u0_W)) > 0)
      throw std::invalid_argument(TermName(problem, t) + ": unbounded potential");
    return nullptr;
  }
  if (t.kind == TermKind::kJoint && !problem.joint(t.joint).SquaresSupported(t.load, &why))
    throw std::invalid_argument(TermName(problem, t) + ": " + why);
  if (IsInteriorElement(t)) {
    switch (NumElementSquares(t.data)) {
      case 12:
        return Interior<12>(t.data, Form::kSquares);
      case 18:
        return Interior<18>(t.data, Form::kSquares);
      case 7:
        return Interior<7>(t.data, Form::kSquares);
      case 13:
        return Interior<13>(t.data, Form::kSquares);
    }
  }
  return Boundary(problem, t, Form::kSquares);
}

double SquaresConstant(const Problem& problem, const Term& t) {
  if (t.kind == TermKind::kElement) return ElementSquaresConstant(t.data);
  if (t.kind == TermKind::kJoint) return problem.joint(t.joint).SquaresConstant(t.load);
  if (t.kind == TermKind::kSupport && problem.support().joint)
    return problem.support().joint->SquaresConstant(t.load);
  return 0;
}

}  // namespace jb
