// SPDX-License-Identifier: MIT
#include "solvers/linalg/scaling.h"

namespace jb {

VecX TangentScale(const Problem& problem) {
  VecX s = VecX::Ones(problem.tangent_size());
  for (const Block& b : problem.blocks())
    if (b.kind == BlockKind::kPosition || b.kind == BlockKind::kSlide)
      s.segment(b.tangent_offset, b.tangent_size).setConstant(problem.length_scale());
  return s;
}

VecX MeshWeights(const Problem& problem) {
  VecX w = VecX::Ones(problem.tangent_size());
  const auto& blocks = problem.blocks();
  for (const BeamLayout& beam : problem.beams()) {
    const double weight = beam.h / problem.length_scale();
    for (int n = 1; n <= beam.elements; ++n)
      for (int blk : {beam.PositionBlock(n), beam.QuaternionBlock(n)})
        w.segment(blocks[blk].tangent_offset, blocks[blk].tangent_size).setConstant(weight);
  }
  return w;
}

}  // namespace jb
