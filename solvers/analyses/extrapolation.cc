// SPDX-License-Identifier: MIT
#include "solvers/analyses/extrapolation.h"

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "models/rotation.h"

namespace jb {
namespace {

void StoreQuat(const Quat& q, double* out) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

// The nearest rotation to A (Frobenius): U V^T of A = U S V^T, with det = +1.
Mat3 NearestRotation(const Mat3& A) {
  const Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) *= -1;
  return U * svd.matrixV().transpose();
}

struct Quantities {  // what is extrapolated, as a flat list with its scale
  std::vector<Vec3> tips;
  std::vector<Mat3> directors;
  std::vector<std::vector<NamedValue>> joints;  // each joint's named state
};

Quantities Read(const Problem& p, const VecX& x) {
  Quantities q;
  for (const auto& beam : NodeFrames(p, x)) {
    q.tips.push_back(beam.back().r_W);
    q.directors.push_back(beam.back().q.toRotationMatrix());
  }
  for (int k = 0; k < p.num_joints(); ++k) {
    double coords[kMaxJointAmbient];
    JointCoordinates(p, k, x, coords);
    q.joints.push_back(p.joint(k).State(coords));
  }
  return q;
}

}  // namespace

Scene RefinedScene(const Scene& scene, int elements_override) {
  Scene fine = scene;
  for (BeamSpec& b : fine.beams)
    b.elements = 2 * (elements_override > 0 ? elements_override : b.elements);
  return fine;
}

VecX ProlongToRefinedMesh(const Problem& coarse, const VecX& x_coarse, const Problem& fine) {
  VecX x = fine.x_ref();
  const auto frames = NodeFrames(coarse, x_coarse);
  const auto& blocks = fine.blocks();
  for (size_t b = 0; b < frames.size(); ++b) {
    const BeamLayout& bl = fine.beams()[b];
    const auto& f = frames[b];
    for (int n = 1; n <= bl.elements; ++n) {
      Vec3 r;
      Quat q;
      if (n % 2 == 0) {
        r = f[n / 2].r_W;
        q = f[n / 2].q;
      } else {
        const NodeFrame& lo = f[n / 2];
        const NodeFrame& hi = f[n / 2 + 1];
        // Cubic Hermite midpoint with the directors d3 as tangents: on an arc the chord's
        // midpoint lies a sagitta h^2 kappa / 8 inside, which the stiff axial mode turns into
        // a large first residual (measured: 13-15 Newton steps on the elastica and the bend at
        // N = 16 -> 32 instead of 3-4).
        const Vec3 chord = hi.r_W - lo.r_W;
        const double l = chord.norm();
        const Vec3 t0 = lo.q * Vec3::UnitZ(), t1 = hi.q * Vec3::UnitZ();
        r = 0.5 * (lo.r_W + hi.r_W) + (l / 8) * (t0 - t1);
        Eigen::Vector4d c = lo.q.coeffs();
        const Eigen::Vector4d d = hi.q.coeffs();
        c += c.dot(d) < 0 ? -d : d;
        q = Quat(c.normalized());
      }
      x.segment<3>(blocks[bl.PositionBlock(n)].offset) = r;
      StoreQuat(q, x.data() + blocks[bl.QuaternionBlock(n)].offset);
    }
  }
  for (int k = 0; k < fine.num_joints(); ++k) {
    const auto& cf = fine.joint_layout(k).coord_blocks;
    const auto& cc = coarse.joint_layout(k).coord_blocks;
    for (size_t i = 0; i < cf.size(); ++i)
      x.segment(blocks[cf[i]].offset, blocks[cf[i]].size) =
          x_coarse.segment(coarse.blocks()[cc[i]].offset, blocks[cf[i]].size);
  }
  if (fine.support().block >= 0)
    x[blocks[fine.support().block].offset] =
        x_coarse[coarse.blocks()[coarse.support().block].offset];
  const auto& sf = fine.support().coord_blocks;
  for (size_t i = 0; i < sf.size(); ++i)
    x.segment(blocks[sf[i]].offset, blocks[sf[i]].size) = x_coarse.segment(
        coarse.blocks()[coarse.support().coord_blocks[i]].offset, blocks[sf[i]].size);
  return x;
}

VecX ExtrapolateState(const Problem& coarse, const VecX& x_coarse, const Problem& fine,
                      const VecX& x_fine) {
  VecX x = x_fine;
  const auto fc = NodeFrames(coarse, x_coarse), ff = NodeFrames(fine, x_fine);
  const auto& blocks = fine.blocks();
  for (size_t b = 0; b < ff.size(); ++b) {
    const BeamLayout& bl = fine.beams()[b];
    const int n = bl.elements;
    // Corrections at the shared nodes 0, 2, ..., n (node 0 of a later beam is the joint's frame).
    std::vector<Vec3> dr(n / 2 + 1);
    std::vector<Mat3> dR(n / 2 + 1);
    for (int k = 0; k <= n / 2; ++k) {
      dr[k] = (ff[b][2 * k].r_W - fc[b][k].r_W) / 3;
      dR[k] = (ff[b][2 * k].q.toRotationMatrix() - fc[b][k].q.toRotationMatrix()) / 3;
    }
    for (int m = 1; m <= n; ++m) {
      const Vec3 r_corr = m % 2 == 0 ? dr[m / 2] : 0.5 * (dr[m / 2] + dr[m / 2 + 1]);
      const Mat3 R_corr = m % 2 == 0 ? dR[m / 2] : Mat3(0.5 * (dR[m / 2] + dR[m / 2 + 1]));
      x.segment<3>(blocks[bl.PositionBlock(m)].offset) = ff[b][m].r_W + r_corr;
      const Quat q(NearestRotation(ff[b][m].q.toRotationMatrix() + R_corr));
      StoreQuat(q, x.data() + blocks[bl.QuaternionBlock(m)].offset);
    }
  }
  // Scalars (4 a - c) / 3; a rotation block through its rotation vector, exp((4 theta_f -
  // theta_c) / 3) (accumulated vectors, QuatLogUnwrapped: a joint's quaternion is continuous).
  auto extrapolate = [&](int fine_block, int coarse_block) {
    const Block& bf = blocks[fine_block];
    const double* a = x_fine.data() + bf.offset;
    const double* c = x_coarse.data() + coarse.blocks()[coarse_block].offset;
    if (bf.kind != BlockKind::kQuaternion) {
      x[bf.offset] = (4 * a[0] - c[0]) / 3;
      return;
    }
    double ta[3], tc[3], t[3], qa[4], qc[4];
    QuatNormalize(a, qa);
    QuatNormalize(c, qc);
    QuatLogUnwrapped(qa, ta);
    QuatLogUnwrapped(qc, tc);
    for (int i = 0; i < 3; ++i) t[i] = (4 * ta[i] - tc[i]) / 3;
    QuatExp(t, x.data() + bf.offset);
  };
  for (int k = 0; k < fine.num_joints(); ++k)
    for (size_t i = 0; i < fine.joint_layout(k).coord_blocks.size(); ++i)
      extrapolate(fine.joint_layout(k).coord_blocks[i], coarse.joint_layout(k).coord_blocks[i]);
  if (fine.support().block >= 0) extrapolate(fine.support().block, coarse.support().block);
  for (size_t i = 0; i < fine.support().coord_blocks.size(); ++i)
    extrapolate(fine.support().coord_blocks[i], coarse.support().coord_blocks[i]);
  for (const Block& blk : blocks)  // an extrapolated slide stays within its stops
    if (blk.kind == BlockKind::kSlide)
      x[blk.offset] = std::clamp(x[blk.offset], blk.lower, blk.upper);
  return x;
}

ExtrapolationResult SolveExtrapolated(const Scene& scene, const AssemblyOptions& options,
                                      const Solver& solver, const SolverOptions& solver_options,
                                      const std::function<VecX(const Problem&)>& start) {
  const auto t0 = std::chrono::steady_clock::now();
  ExtrapolationResult r;
  const Problem coarse(scene, options);
  r.x_coarse = start ? start(coarse) : coarse.x_ref();
  r.coarse = solver.Solve(coarse, solver_options, &r.x_coarse);
  AssemblyOptions fine_options = options;
  fine_options.elements_override = 0;
  const Problem fine(RefinedScene(scene, options.elements_override), fine_options);
  r.x_fine = ProlongToRefinedMesh(coarse, r.x_coarse, fine);
  r.fine = solver.Solve(fine, solver_options, &r.x_fine);

  const Quantities c = Read(coarse, r.x_coarse), f = Read(fine, r.x_fine);
  const double L = fine.length_scale();
  double e = 0;
  for (size_t b = 0; b < f.tips.size(); ++b) {
    ExtrapolatedBeam eb;
    eb.id = scene.beams[b].id;
    eb.tip_position = (4 * f.tips[b] - c.tips[b]) / 3;
    eb.tip_directors = NearestRotation((4 * f.directors[b] - c.directors[b]) / 3);
    e = std::max(e, (f.tips[b] - c.tips[b]).lpNorm<Eigen::Infinity>() / L);
    e = std::max(e, (f.directors[b] - c.directors[b]).lpNorm<Eigen::Infinity>());
    r.beams.push_back(eb);
  }
  for (size_t k = 0; k < f.joints.size(); ++k) {
    ExtrapolatedJoint j;
    for (size_t i = 0; i < f.joints[k].size(); ++i) {
      NamedValue v = f.joints[k][i];
      const double cv = c.joints[k][i].value;
      e = std::max(e, std::abs(v.value - cv) / (v.length ? L : 1.0));
      v.value = (4 * v.value - cv) / 3;
      if (v.name == "angle") j.angle = v.value;
      if (v.name == "slide") j.slide = v.value;
      j.values.push_back(v);
    }
    r.joints.push_back(j);
  }
  r.error_estimate = e / 3;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace jb
