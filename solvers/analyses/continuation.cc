// SPDX-License-Identifier: MIT
#include "solvers/analyses/continuation.h"

#include <cmath>
#include <sstream>

#include "solvers/analyses/buckling.h"

namespace jb {
namespace {

// Per joint, the path's columns: the contract's angle and slide (0 when the joint has none),
// then the joint's other named state values (JointModel::State), in its order.
std::vector<NamedValue> PathJointValues(const Problem& p, const VecX& x, int k) {
  double coords[kMaxJointAmbient];
  JointCoordinates(p, k, x, coords);
  std::vector<NamedValue> out = {{"angle", 0}, {"slide", 0, true}};
  for (const NamedValue& v : p.joint(k).State(coords)) {
    if (v.name == "angle")
      out[0].value = v.value;
    else if (v.name == "slide")
      out[1].value = v.value;
    else
      out.push_back(v);
  }
  return out;
}

PathPoint Measure(const Problem& p, const VecX& x, int step, double lambda, const Report& r) {
  PathPoint pt;
  pt.step = step;
  pt.lambda = lambda;
  pt.report = r;
  pt.x = x;
  const auto frames = NodeFrames(p, x);
  const NodeFrame& tip = frames.back().back();
  pt.tip_W = tip.r_W;
  pt.tip_rotation = Eigen::AngleAxisd(tip.q * p.beams().back().q_ref.back().conjugate()).angle();
  for (int k = 0; k < p.num_joints(); ++k)
    for (const NamedValue& v : PathJointValues(p, x, k)) pt.joint_coordinates.push_back(v.value);
  return pt;
}

// Nodal forces along the displacements of the linearised buckling mode, summing in magnitude
// to imperfection * F_s.
std::vector<NodalForce> ImperfectionForces(const Scene& scene, const Solver& solver,
                                           const SolverOptions& so, const PathOptions& po,
                                           const Problem& p0) {
  BucklingOptions bo;
  bo.elements_override = po.elements_override;
  const LinearBuckling lb = EstimateLinearBuckling(scene, solver, so, bo);
  std::vector<NodalForce> forces;
  if (!lb.ok) return forces;
  double total = 0;
  for (size_t b = 0; b < p0.beams().size(); ++b)
    for (int n = 1; n <= p0.beams()[b].elements; ++n) {
      const Block& blk = p0.blocks()[p0.beams()[b].PositionBlock(n)];
      const Vec3 d = lb.mode_tangent.segment<3>(blk.tangent_offset);
      forces.push_back({int(b), n, d});
      total += d.norm();
    }
  const double F_s = Problem(scene, {po.elements_override, 1.0, {}}).force_scale();
  for (NodalForce& f : forces) f.F_W *= po.imperfection * F_s / total;
  return forces;
}

}  // namespace

std::vector<PathPoint> FollowPath(const Scene& scene, const Solver& solver, const SolverOptions& so,
                                  const PathOptions& po,
                                  const std::function<void(const PathPoint&)>& on_point) {
  std::vector<PathPoint> path;
  AssemblyOptions ao{po.elements_override, 0.0, {}};
  Problem p0(scene, ao);
  VecX x = p0.x_ref();
  if (po.imperfection != 0) ao.extra_forces = ImperfectionForces(scene, solver, so, po, p0);
  // A path follows the branch it is on, stable or not: no escape from a saddle (a perfect
  // column stays straight and reports where it loses stability; an imperfection leads it onto
  // the buckled branch).
  SolverOptions tracking = so;
  tracking.escape_saddles = false;
  for (int k = 1; k <= po.steps; ++k) {
    const double lambda = po.lambda_end * k / po.steps;
    ao.load_factor = lambda;
    Problem p(scene, ao);
    const Report r = solver.Solve(p, tracking, &x);
    path.push_back(Measure(p, x, k, lambda, r));
    if (on_point) on_point(path.back());
    if (!r.converged()) break;
  }
  return path;
}

std::string PathCsvHeader(const Scene& scene) {
  std::string h = "step,lambda,status,iterations,residual,energy,tip_x,tip_y,tip_z,tip_rotation";
  AssemblyOptions one;
  one.elements_override = 1;  // the joints' models only
  const Problem p(scene, one);
  for (int k = 0; k < p.num_joints(); ++k)
    for (const NamedValue& v : PathJointValues(p, p.x_ref(), k))
      h += ",joint" + std::to_string(k + 1) + "_" + v.name;
  return h + ",negative_eigenvalues,stable";
}

std::string PathCsvRow(const PathPoint& p) {
  std::ostringstream os;
  os.precision(17);
  os << p.step << "," << p.lambda << "," << ToString(p.report.status) << "," << p.report.iterations
     << "," << p.report.residual << "," << p.report.energy << "," << p.tip_W.x() << ","
     << p.tip_W.y() << "," << p.tip_W.z() << "," << p.tip_rotation;
  for (double c : p.joint_coordinates) os << "," << c;
  // The inertia of the reduced tangent at the point (Report::negative_eigenvalues; -1 and an
  // empty `stable` when it could not be factored): where the path loses stability.
  const int neg = p.report.negative_eigenvalues;
  os << "," << neg << "," << (neg < 0 ? "" : neg == 0 ? "1" : "0");
  return os.str();
}

}  // namespace jb
