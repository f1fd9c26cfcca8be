// SPDX-License-Identifier: MIT
#include "solvers/analyses/extrapolation.h"

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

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

std::vector<double> RichardsonWeights(int levels) {
  if (levels < 2 || levels > 3)
    throw std::invalid_argument("extrapolation levels must be 2 or 3, not " +
                                std::to_string(levels));
  // Rows k = 0 ... L-1: sum_i w_i 4^(-i k) = [k == 0] (h_i = h / 2^i, the error in h^(2k)).
  Eigen::MatrixXd A(levels, levels);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(levels);
  b[0] = 1;
  for (int k = 0; k < levels; ++k)
    for (int i = 0; i < levels; ++i) A(k, i) = std::pow(4.0, -double(i * k));
  const Eigen::VectorXd w = A.fullPivLu().solve(b);
  return std::vector<double>(w.data(), w.data() + levels);
}

double RichardsonCombine(const std::vector<double>& values) {
  const std::vector<double> w = RichardsonWeights(int(values.size()));
  double x = 0;
  for (size_t i = 0; i < values.size(); ++i) x += w[i] * values[i];
  return x;
}

namespace {

// Weights of the Lagrange interpolant at t through the integer nodes j0 ... j0 + p - 1.
std::vector<double> LagrangeWeights(double t, int j0, int p) {
  std::vector<double> l(p, 1.0);
  for (int a = 0; a < p; ++a)
    for (int c = 0; c < p; ++c)
      if (c != a) l[a] *= (t - (j0 + c)) / double(a - c);
  return l;
}

}  // namespace

VecX ExtrapolateState(const std::vector<const Problem*>& meshes, const std::vector<VecX>& states) {
  const int L = int(meshes.size());
  const std::vector<double> w = RichardsonWeights(L);
  const Problem& fine = *meshes.back();
  const VecX& x_fine = states.back();
  VecX x = x_fine;
  std::vector<std::vector<std::vector<NodeFrame>>> frames;
  for (int i = 0; i < L; ++i) frames.push_back(NodeFrames(*meshes[i], states[i]));
  const auto& ff = frames.back();
  const auto& blocks = fine.blocks();
  const int stride = 1 << (L - 1);  // finest nodes per coarsest element
  for (size_t b = 0; b < ff.size(); ++b) {
    const BeamLayout& bl = fine.beams()[b];
    const int n = bl.elements, nc = n / stride;
    // Corrections at the shared nodes 0 ... nc (node 0 of a later beam is the joint's frame).
    std::vector<Vec3> dr(nc + 1, Vec3::Zero());
    std::vector<Mat3> dR(nc + 1, Mat3::Zero());
    for (int k = 0; k <= nc; ++k) {
      for (int i = 0; i < L; ++i) {
        const NodeFrame& f = frames[i][b][k << i];
        dr[k] += w[i] * f.r_W;
        dR[k] += w[i] * f.q.toRotationMatrix();
      }
      dr[k] -= ff[b][k * stride].r_W;
      dR[k] -= ff[b][k * stride].q.toRotationMatrix();
    }
    const int p = std::min(2 * (L - 1), nc + 1);  // interpolation points
    for (int m = 1; m <= n; ++m) {
      Vec3 r_corr = Vec3::Zero();
      Mat3 R_corr = Mat3::Zero();
      if (m % stride == 0) {
        r_corr = dr[m / stride];
        R_corr = dR[m / stride];
      } else {
        const double t = double(m) / stride;
        const int j0 = std::clamp(m / stride - (p / 2 - 1), 0, nc + 1 - p);
        const std::vector<double> l = LagrangeWeights(t, j0, p);
        for (int a = 0; a < p; ++a) {
          r_corr += l[a] * dr[j0 + a];
          R_corr += l[a] * dR[j0 + a];
        }
      }
      x.segment<3>(blocks[bl.PositionBlock(m)].offset) = ff[b][m].r_W + r_corr;
      const Quat q(NearestRotation(ff[b][m].q.toRotationMatrix() + R_corr));
      StoreQuat(q, x.data() + blocks[bl.QuaternionBlock(m)].offset);
    }
  }
  // Scalars sum w_i a_i; a rotation block through its rotation vector, exp(sum w_i theta_i)
  // (accumulated vectors, QuatLogUnwrapped: a joint's quaternion is continuous).
  auto extrapolate = [&](auto block_of) {
    const Block& bf = blocks[block_of(fine)];
    if (bf.kind != BlockKind::kQuaternion) {
      double v = 0;
      for (int i = 0; i < L; ++i)
        v += w[i] * states[i][meshes[i]->blocks()[block_of(*meshes[i])].offset];
      x[bf.offset] = v;
      return;
    }
    double t[3] = {0, 0, 0};
    for (int i = 0; i < L; ++i) {
      double qi[4], ti[3];
      QuatNormalize(states[i].data() + meshes[i]->blocks()[block_of(*meshes[i])].offset, qi);
      QuatLogUnwrapped(qi, ti);
      for (int c = 0; c < 3; ++c) t[c] += w[i] * ti[c];
    }
    QuatExp(t, x.data() + bf.offset);
  };
  for (int k = 0; k < fine.num_joints(); ++k)
    for (size_t i = 0; i < fine.joint_layout(k).coord_blocks.size(); ++i)
      extrapolate([&](const Problem& p) { return p.joint_layout(k).coord_blocks[i]; });
  if (fine.support().block >= 0) extrapolate([](const Problem& p) { return p.support().block; });
  for (size_t i = 0; i < fine.support().coord_blocks.size(); ++i)
    extrapolate([&](const Problem& p) { return p.support().coord_blocks[i]; });
  for (const Block& blk : blocks)  // an extrapolated slide stays within its stops
    if (blk.kind == BlockKind::kSlide)
      x[blk.offset] = std::clamp(x[blk.offset], blk.lower, blk.upper);
  return x;
}

VecX ExtrapolateState(const Problem& coarse, const VecX& x_coarse, const Problem& fine,
                      const VecX& x_fine) {
  return ExtrapolateState({&coarse, &fine}, {x_coarse, x_fine});
}

bool ExtrapolationResult::converged() const {
  for (const Report& r : reports)
    if (!r.converged()) return false;
  return !reports.empty();
}

Report ExtrapolationResult::Total() const {
  Report total = CombineReports(reports);
  // The time around all the levels (prolongation and extrapolation included), without the
  // process's one-off warm-up, which is reported apart (setup_seconds).
  total.wall_seconds = wall_seconds - total.setup_seconds;
  return total;
}

ExtrapolationResult SolveExtrapolated(const Scene& scene, const AssemblyOptions& options,
                                      const Solver& solver, const SolverOptions& solver_options,
                                      const std::function<VecX(const Problem&)>& start,
                                      int levels) {
  const auto t0 = std::chrono::steady_clock::now();
  ExtrapolationResult r;
  r.levels = levels;
  const std::vector<double> w = RichardsonWeights(levels);
  // The estimate's weights: w minus those of one level fewer on the finest meshes ({-1/3, 1/3};
  // {1/45, -5/45, 4/45}), applied to the solutions directly (no difference of rounded sums).
  std::vector<double> d = w;
  const std::vector<double> w_less =
      levels > 2 ? RichardsonWeights(levels - 1) : std::vector<double>{1.0};
  for (size_t i = 0; i < w_less.size(); ++i) d[i + 1] -= w_less[i];
  std::vector<std::unique_ptr<Problem>> meshes;
  meshes.push_back(std::make_unique<Problem>(scene, options));
  r.states.push_back(start ? start(*meshes[0]) : meshes[0]->x_ref());
  r.reports.push_back(solver.Solve(*meshes[0], solver_options, &r.states[0]));
  AssemblyOptions fine_options = options;
  fine_options.elements_override = 0;
  Scene refined = scene;
  for (int i = 1; i < levels; ++i) {
    refined = RefinedScene(refined, i == 1 ? options.elements_override : 0);
    meshes.push_back(std::make_unique<Problem>(refined, fine_options));
    r.states.push_back(ProlongToRefinedMesh(*meshes[i - 1], r.states[i - 1], *meshes[i]));
    r.reports.push_back(solver.Solve(*meshes[i], solver_options, &r.states[i]));
  }
  r.finest_scene = refined;

  std::vector<Quantities> q;
  for (int i = 0; i < levels; ++i) q.push_back(Read(*meshes[i], r.states[i]));
  const double L = meshes.back()->length_scale();
  // sum_i weights_i v(q[first + i]): the combination of the finest weights.size() levels.
  auto combine = [&](const std::vector<double>& weights, auto v) {
    const size_t first = q.size() - weights.size();
    decltype(v(q[0])) x = weights[0] * v(q[first]);
    for (size_t i = 1; i < weights.size(); ++i) x += weights[i] * v(q[first + i]);
    return x;
  };
  double e = 0;
  for (size_t b = 0; b < q[0].tips.size(); ++b) {
    ExtrapolatedBeam eb;
    eb.id = scene.beams[b].id;
    auto tip = [b](const Quantities& x) -> Vec3 { return x.tips[b]; };
    auto dir = [b](const Quantities& x) -> Mat3 { return x.directors[b]; };
    eb.tip_position = combine(w, tip);
    const Mat3 D = combine(w, dir);
    eb.tip_directors = NearestRotation(D);
    e = std::max(e, combine(d, tip).lpNorm<Eigen::Infinity>() / L);
    e = std::max(e, combine(d, dir).lpNorm<Eigen::Infinity>());
    r.beams.push_back(eb);
  }
  for (size_t k = 0; k < q[0].joints.size(); ++k) {
    ExtrapolatedJoint j;
    for (size_t i = 0; i < q.back().joints[k].size(); ++i) {
      NamedValue v = q.back().joints[k][i];
      auto value = [k, i](const Quantities& x) { return x.joints[k][i].value; };
      v.value = combine(w, value);
      e = std::max(e, std::abs(combine(d, value)) / (v.length ? L : 1.0));
      if (v.name == "angle") j.angle = v.value;
      if (v.name == "slide") j.slide = v.value;
      j.values.push_back(v);
    }
    r.joints.push_back(j);
  }
  r.error_estimate = e;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace jb
