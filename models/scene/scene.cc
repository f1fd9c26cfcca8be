// SPDX-License-Identifier: MIT
#include "models/scene/scene.h"

namespace jb {

Vec3 DefaultNormal(const Vec3& d3) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(d3[i]) < std::abs(d3[k])) k = i;
  Vec3 e = Vec3::Unit(k);
  return (e - e.dot(d3) * d3).normalized();
}

Mat3 FrameFromDirectionNormal(const Vec3& d3, const Vec3& d1) {
  Mat3 R;
  R.col(0) = d1;
  R.col(1) = d3.cross(d1);
  R.col(2) = d3;
  return R;
}

}  // namespace jb
