// SPDX-License-Identifier: MIT
// `jointbench verify --write-scene OUT.yaml`: the manufactured problem as a scene file that
// `jointbench solve` reads. It is the verified scene's file with
//   name        NAME-manufactured;
//   elements    of every beam, N (the finest mesh verified);
//   kinematics  the one verified;
//   plugins     the resolved paths (absolute: OUT.yaml can be written anywhere);
//   loads       per beam a distributed_force whose `polynomial` is the manufactured density fitted
//               in world components (VerifyResult::density_polynomials), and the manufactured tip
//               force on the last beam;
// everything else (sections, joints, support, the solver block) as the file has it; comments
// are not kept. Its first lines say what it is, and the fit's residual: solving it reproduces
// verify's solve on N elements to that residual.
#pragma once

#include <string>

#include "bench/verify/manufactured.h"
#include "models/scene/scene.h"

namespace jb {

// Throws InputError for a scene without a file (built in code), and std::runtime_error when
// OUT cannot be written.
void WriteManufacturedScene(const Scene& scene, const VerifyResult& result, int elements,
                            const std::string& path);

}  // namespace jb
