// SPDX-License-Identifier: MIT
// Linear-algebra aliases shared by the whole project.
//
// Notation (README "Notation"): a suffix names the frame of a quantity. `_W` is the spatial
// (world) frame {e^a} of the report (§2.1); `_mat` is the material frame of the directors
// {d_1, d_2, d_3}. A rotation `R_WB` maps components in frame B to components in W, so the
// directors of a section are the columns of `R_WB`: d_j = R_WB e_j.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace jb {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using VecX = Eigen::VectorXd;

}  // namespace jb
