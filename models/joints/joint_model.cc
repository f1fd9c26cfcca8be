// SPDX-License-Identifier: MIT
#include "models/joints/joint_model.h"

#include "models/rotation.h"

namespace jb {

int JointModel::AmbientSize() const {
  int n = 0;
  for (int i = 0; i < NumCoordinates(); ++i) n += jb::AmbientSize(Kind(i));
  return n;
}

int JointModel::TangentSize() const {
  int n = 0;
  for (int i = 0; i < NumCoordinates(); ++i) n += jb::TangentSize(Kind(i));
  return n;
}

void SeedCoordinates(const JointModel& joint, const double* coords, const double* dxi, JetD* out) {
  for (int i = 0; i < joint.NumCoordinates(); ++i) {
    const CoordinateKind k = joint.Kind(i);
    if (k == CoordinateKind::kRotation) {
      const double w[4] = {0, 0.5 * dxi[0], 0.5 * dxi[1], 0.5 * dxi[2]};
      double dq[4];
      QuatMul(w, coords, dq);
      for (int c = 0; c < 4; ++c) {
        out[c] = JetD(coords[c]);
        out[c].v[0] = dq[c];
      }
    } else {
      out[0] = JetD(coords[0]);
      out[0].v[0] = dxi[0];
    }
    coords += AmbientSize(k);
    out += AmbientSize(k);
    dxi += TangentSize(k);
  }
}

std::vector<NamedValue> JointModel::State(const double* coords) const {
  std::vector<NamedValue> state;
  for (int i = 0; i < NumCoordinates(); ++i) {
    const std::string name = CoordinateName(i);
    if (Kind(i) == CoordinateKind::kRotation) {
      double theta[3];
      QuatLogUnwrapped(coords, theta);
      for (int c = 0; c < 3; ++c) state.push_back({name + "_" + std::to_string(c + 1), theta[c]});
    } else {
      state.push_back({name, coords[0], Kind(i) == CoordinateKind::kSlide});
    }
    coords += jb::AmbientSize(Kind(i));
  }
  return state;
}

}  // namespace jb
