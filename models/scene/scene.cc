// SPDX-License-Identifier: MIT
#include "models/scene/scene.h"

namespace jb {

Vec3 DefaultNormal(const Vec3& d3) {
  // The world z axis, unless d3 is close to it (then x). For the default direction z this
  // gives d1 = x, d2 = y; for a chain in the x-y plane, d1 = z is the out-of-plane director,
  // so the example of docs/design.md (direction x, pivot about director 1) bends in its plane.
  const Vec3 e = std::abs(d3.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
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
