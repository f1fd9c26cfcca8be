// SPDX-License-Identifier: MIT
// `jointbench verify` (bench/verify/manufactured.h): every example scene of data/scenes, both
// kinematics, at order 2 and at order 4 extrapolated, with the default solver; a first-order
// lumping (the test switch VerifyOptions::wrong_lumping) is reported as order 1, not passed;
// what cannot be manufactured is refused naming file, line and key; the command line's exit
// codes and the JSON keys of the contract; --write-scene's file reproduces the manufactured
// problem. The three-beam chains with every joint type and every
// solver are in tests/models/joints/every_joint_type_test.cc.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "bench/verify/manufactured.h"
#include "bench/verify/manufactured_scene.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "tests/support/shell.h"

namespace jb {
namespace {

// Three Richardson levels on their default meshes (2, 4, 8, 16; finest solves 8 ... 64) with
// the default solver: order 6 (errors from 3e-7 at N = 2 to the solves' floor at 16).
TEST(Verify, EveryExampleSceneAtOrderSixWithThreeLevels) {
  for (const auto& entry : std::filesystem::directory_iterator(JB_SOURCE_DIR "/data/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    for (Kinematics k : {Kinematics::kMidpoint, Kinematics::kHelicoidal}) {
      Scene scene = ReadSceneFile(entry.path().string());
      scene.kinematics = k;
      VerifyOptions o;
      o.extrapolate_levels = 3;
      o.elements = DefaultVerifyMeshes(3);
      const VerifyResult r = Verify(scene, *MakeSolver("newton-rtr"), {}, o);
      SCOPED_TRACE(entry.path().filename().string() +
                   (k == Kinematics::kMidpoint ? " midpoint" : " helicoidal"));
      EXPECT_TRUE(r.passed) << r.message << " joints " << r.order_joints << " exact "
                            << r.joints_exact << " last joint error "
                            << r.levels.back().joint_error;
      EXPECT_EQ(r.expected_order, 6);
      EXPECT_NEAR(r.order_position, 6, 0.6);
      EXPECT_NEAR(r.order_rotation, 6, 0.6);
    }
  }
}

TEST(Verify, EveryExampleSceneAtOrderTwoAndFourExtrapolated) {
  for (const auto& entry : std::filesystem::directory_iterator(JB_SOURCE_DIR "/data/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    for (Kinematics k : {Kinematics::kMidpoint, Kinematics::kHelicoidal})
      for (bool extrapolate : {false, true}) {
        Scene scene = ReadSceneFile(entry.path().string());
        scene.kinematics = k;
        VerifyOptions o;  // the default meshes, 8 to 64 (the extrapolated errors of the finest
        o.extrapolate_levels =
            extrapolate ? 2 : 0;  // reach the solves' floor: orders from the meshes above)
        const VerifyResult r = Verify(scene, *MakeSolver("newton-rtr"), {}, o);
        const double expected = extrapolate ? 4 : 2;
        SCOPED_TRACE(entry.path().filename().string() +
                     (k == Kinematics::kMidpoint ? " midpoint" : " helicoidal") +
                     (extrapolate ? " extrapolated" : ""));
        EXPECT_TRUE(r.passed) << r.message;
        EXPECT_NEAR(r.order_position, expected, 0.1 * expected);
        EXPECT_NEAR(r.order_rotation, expected, 0.1 * expected);
        if (r.has_joints && !r.joints_exact) EXPECT_NEAR(r.order_joints, expected, 0.1 * expected);
        EXPECT_LT(r.levels.back().position_error, extrapolate ? 1e-8 : 1e-4);
      }
  }
}

TEST(Verify, AWrongLumpingIsReportedAsOrderOne) {
  const Scene scene = ReadSceneFile(JB_SOURCE_DIR "/data/scenes/cantilever_moment.yaml");
  VerifyOptions o;
  o.wrong_lumping = true;
  const VerifyResult r = Verify(scene, *MakeSolver("newton-rtr"), {}, o);
  EXPECT_FALSE(r.passed);
  EXPECT_NEAR(r.order_position, 1.0, 0.2);
  std::printf("wrong lumping: orders position %.3f, rotation %.3f\n", r.order_position,
              r.order_rotation);
}

// --write-scene: the manufactured problem on the finest mesh, as a scene file; solving that file
// (through the scene reader, the polynomial loads and their lumping) gives the state verify
// solved: the same largest position and rotation errors against the manufactured state.
TEST(Verify, TheWrittenSceneReproducesTheManufacturedProblem) {
  for (const char* name : {"two_link_pivot.yaml", "ball_chain.yaml", "cylindrical.yaml"}) {
    SCOPED_TRACE(name);
    const Scene scene = ReadSceneFile(std::string(JB_SOURCE_DIR "/data/scenes/") + name);
    VerifyOptions o;
    o.elements = {8, 16};
    const std::unique_ptr<Solver> solver = MakeSolver("newton-rtr");
    SolverOptions so;
    so.tolerance = 1e-12;
    const VerifyResult r = Verify(scene, *solver, so, o);
    ASSERT_TRUE(r.passed) << r.message;
    EXPECT_LT(r.density_fit_error, 1e-11);
    const std::string out = ::testing::TempDir() + "jb_manufactured_" + name;
    WriteManufacturedScene(scene, r, 16, out);
    const Scene written = ReadSceneFile(out);
    EXPECT_EQ(written.name, scene.name + "-manufactured");
    const Problem p(written);
    VecX x = p.x_ref();
    ASSERT_TRUE(solver->Solve(p, so, &x).converged());
    const auto frames = NodeFrames(p, x);
    double position = 0, rotation = 0;
    for (size_t b = 0; b < frames.size(); ++b) {
      ASSERT_EQ(frames[b].size(), 17u);
      for (size_t n = 0; n < frames[b].size(); ++n) {
        position = std::max(
            position, (frames[b][n].r_W - r.exact_nodes[b][n].r_W).norm() / scene.TotalLength());
        rotation = std::max(rotation, frames[b][n].q.angularDistance(r.exact_nodes[b][n].q));
      }
    }
    const VerifyLevel& finest = r.levels.back();
    EXPECT_NEAR(position, finest.position_error, 1e-8 * finest.position_error);
    EXPECT_NEAR(rotation, finest.rotation_error, 1e-8 * finest.rotation_error);
  }
  // The command line: verify writes it, solve reads it.
  const std::string out = ::testing::TempDir() + "jb_manufactured_cli.yaml";
  const std::string bin = JB_BINARY;
  const auto [v, v_status] = testing::Shell(bin +
                                            " verify " JB_SOURCE_DIR
                                            "/data/scenes/cylindrical.yaml --elements 4,8 "
                                            "--write-scene " +
                                            out);
  EXPECT_EQ(v_status, 0) << v;
  EXPECT_NE(v.find("manufactured problem on 8 elements per beam"), std::string::npos) << v;
  const auto [s, s_status] = testing::Shell(bin + " solve " + out + " --solver newton-rtr");
  EXPECT_EQ(s_status, 0) << s;
  const auto [bad, bad_status] =
      testing::Shell(bin + " verify " JB_SOURCE_DIR
                           "/data/scenes/cylindrical.yaml --elements 4,8 "
                           "--write-scene /nonexistent-dir/x.yaml");
  EXPECT_EQ(bad_status, 2) << bad;
}

// The default amplitude is the bending the scene's loads induce: a cantilever under an end
// moment M about d2 bends uniformly, curvature M / EI (the discrete chain is exact in pure
// bending), so the amplitude is L M / EI, clamped to [0.15, 0.3]; without loads the default 0.3.
TEST(Verify, TheDefaultAmplitudeIsTheBendingTheScenesLoadsInduce) {
  const auto scene = [](double M, double EI, double L) {
    char text[600];
    std::snprintf(text, sizeof text,
                  "name: bending\nbeams:\n  - {id: b, length: %.17g, elements: 16, section: {EA: "
                  "1e4, GA: 1e4, "
                  "EI: %.17g, GJ: 1.0}, direction: [1, 0, 0], normal: [0, 1, 0]}\n"
                  "loads:\n  - {type: tip_moment, beam: b, value: [0, 0, %.17g]}\n",
                  L, EI, M);
    return ReadSceneString(text, "bending.yaml");
  };
  const auto solver = MakeSolver("newton-rtr");
  for (const auto& [M, EI, L] :
       {std::tuple{0.1, 1.0, 2.0}, std::tuple{0.5, 2.0, 1.0}, std::tuple{0.06, 0.25, 1.0},
        std::tuple{3.0, 1.0, 1.0}, std::tuple{0.01, 1.0, 1.0}}) {
    SCOPED_TRACE(::testing::Message() << "M " << M << " EI " << EI << " L " << L);
    std::string source;
    const double a = SceneAmplitude(scene(M, EI, L), &source);
    EXPECT_EQ(source, "scene");
    EXPECT_NEAR(a, std::clamp(L * M / EI, 0.15, 0.3), 1e-9);
  }
  std::string source;
  Scene unloaded = scene(0.2, 1.0, 1.0);
  unloaded.loads.clear();
  EXPECT_EQ(SceneAmplitude(unloaded, &source), 0.3);
  EXPECT_NE(source.find("no loads"), std::string::npos) << source;
  VerifyOptions o;
  o.elements = {8, 16};
  const VerifyResult r = Verify(scene(0.2, 1.0, 1.0), *solver, {}, o);
  EXPECT_NEAR(r.amplitude, 0.2, 1e-9);
  EXPECT_EQ(r.amplitude_source, "scene");
  EXPECT_TRUE(r.passed) << r.order_position << " " << r.order_rotation;
}

// A soft pivot (kappa = 1e-4 and 1e-8 EI/L, the extremes suite's) turns by M / kappa, and a
// slide against a stop at 1e-9 L moves by the force it transmits: the wrench the joint's child
// transmits is scaled down until the coordinate is moderate, and the rest of the state keeps
// the full amplitude. A turn stays away from 0 (a real test of the joint), the orders are 2,
// and a pivot's scale is about kappa / (the unscaled moment).
TEST(Verify, ASoftJointKeepsTheAmplitudeAndScalesTheWrenchItTransmits) {
  for (const char* name : {"pivot-1e-04-cosine", "pivot-1e-08-cosine", "pivot-1e-08-linear",
                           "pivot-1e-14-linear", "stop-1e-09-pull"}) {
    SCOPED_TRACE(name);
    // pivot-1e-14-linear: the 1e-8 scene with kappa 1e-14, below what a joint residual relative
    // to the section resolves (it was once accepted unturned).
    const bool tiny = std::string(name) == "pivot-1e-14-linear";
    const std::string path = std::string(JB_SOURCE_DIR "/data/extremes/") +
                             (tiny ? "pivot-1e-08-linear" : name) + ".yaml";
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (tiny) text.replace(text.find("kappa: 1e-08"), 12, "kappa: 1e-14");
    const Scene scene = ReadSceneString(text, path);
    VerifyOptions o;
    o.elements = {8, 16, 32};
    o.amplitude = 0.3;
    const VerifyResult r = Verify(scene, *MakeSolver("newton-rtr"), {}, o);
    EXPECT_TRUE(r.passed) << r.message;
    EXPECT_EQ(r.amplitude, o.amplitude);
    ASSERT_EQ(r.joint_wrench_scales.size(), 1u);
    if (std::string(name).rfind("stop", 0) == 0) {
      EXPECT_LT(r.joint_wrench_scales[0], 1e-6);
      EXPECT_TRUE(r.joints_exact);  // a slide is set by the force alone
      EXPECT_NEAR(r.order_position, 2, 0.2);
      EXPECT_NEAR(r.order_rotation, 2, 0.2);
      continue;
    }
    const double kappa = scene.joints[0].Number("kappa");
    EXPECT_GT(r.joint_wrench_scales[0], 0.1 * kappa);
    EXPECT_LT(r.joint_wrench_scales[0], 10 * kappa);
    const double turn = std::abs(r.joint_coordinates[0][0]);
    EXPECT_GT(turn, 0.05);
    EXPECT_LE(turn, 0.5);
    EXPECT_NEAR(r.order_position, 2, 0.2);
    EXPECT_NEAR(r.order_rotation, 2, 0.2);
    EXPECT_NEAR(r.order_joints, 2, 0.2);
  }
}

// A slide inside a stop at 1e-9 L (3.5e-10 L manufactured) is carried exactly by the discrete
// chain (its force alone sets it), so its errors are the solves' own. Solved to 1e-8 they are
// up to 1e-9, above the exact-by-rounding bound and never above 10 x tolerance, and show no
// order: re-solved 100 times tighter they fall, and the joints are reported exact. At the
// default tolerance the run passes, its joints exact either way.
TEST(Verify, AJointErrorThatIsTheSolvesOwnFallsWhenSolvedTighter) {
  const Scene scene = ReadSceneFile(JB_SOURCE_DIR "/data/extremes/stop-1e-09-pull.yaml");
  VerifyOptions o;
  o.extrapolate_levels = 2;
  SolverOptions loose;
  loose.tolerance = 1e-8;
  const VerifyResult r = Verify(scene, *MakeSolver("ceres-energy"), loose, o);
  double largest = 0;
  for (const VerifyLevel& l : r.levels) largest = std::max(largest, l.joint_error);
  EXPECT_GT(largest, 1e-11);  // not exact by rounding: the solve's own
  EXPECT_LE(largest, 10 * loose.tolerance);
  EXPECT_TRUE(r.joints_exact);
  EXPECT_TRUE(r.joints_resolved_tighter);
  const VerifyResult d = Verify(scene, *MakeSolver("ceres-energy"), {}, o);
  EXPECT_TRUE(d.joints_exact);
  EXPECT_TRUE(d.passed) << d.order_position << " " << d.order_rotation;
}

// A joint support is manufactured like a joint whose parent is the fixed frame: a ball
// (spherical, kappa 2) and a universal support (kappa 1 and 3) under a pivot chain, at order 2
// and 4 extrapolated, the support's coordinates among the joint errors; a ball of kappa 1e-6
// turns under the chain's torsion, which no force density changes, so its amplitude is reduced.
// A pivot support about either bending director: the first beam's start moment about it is
// zero, its angle 0.3 rad (the amplitude) and among the joint errors.
TEST(Verify, SupportsWithCoordinatesAreSolvedLikeJoints) {
  const std::string chain =
      "beams:\n"
      "  - {id: a, length: 1.0, elements: 8, section: {EA: 1000, GA: 1000, EI: 1.0, GJ: 1.0}}\n"
      "  - {id: b, length: 1.0, elements: 8, section: {EA: 1000, GA: 1000, EI: 1.0, GJ: 1.0}}\n"
      "joints:\n  - {type: pivot, axis: 1, kappa: 1.0}\n";
  for (const char* support :
       {"{type: spherical, kappa: 2.0}", "{type: universal, axes: [1, 2], kappa: [1.0, 3.0]}",
        "{type: spherical, kappa: 1e-6}", "{type: pivot, axis: [1, 0, 0]}",
        "{type: pivot, axis: [0, 1, 0]}"}) {
    for (int levels : {0, 2}) {
      SCOPED_TRACE(std::string(support) + (levels ? " extrapolated" : ""));
      const Scene scene =
          ReadSceneString("name: s\n" + chain + "support: " + support + "\n", "s.yaml");
      VerifyOptions o;
      o.elements = {8, 16, 32};
      o.amplitude = 0.3;
      o.extrapolate_levels = levels;
      const VerifyResult r = Verify(scene, *MakeSolver("newton-rtr"), {}, o);
      const double expected = levels ? 4 : 2;
      EXPECT_TRUE(r.passed) << r.message;
      const bool universal = std::string(support).find("universal") != std::string::npos;
      const bool pivot = std::string(support).find("pivot") != std::string::npos;
      // two angles, the pivot's angle, a quaternion
      EXPECT_EQ(r.support_coordinates.size(), universal ? 2u : pivot ? 1u : 4u);
      EXPECT_NEAR(r.order_position, expected, 0.1 * expected);
      EXPECT_NEAR(r.order_rotation, expected, 0.1 * expected);
      EXPECT_FALSE(r.joints_exact);  // turns are never set by the force alone
      EXPECT_NEAR(r.order_joints, expected, 0.1 * expected);
      const bool soft = std::string(support).find("1e-6") != std::string::npos;
      if (soft)
        EXPECT_LT(r.amplitude, 0.01);
      else
        EXPECT_EQ(r.amplitude, o.amplitude);
    }
  }
}

TEST(Verify, RefusesWhatItCannotManufacture) {
  const std::string beam =
      "beams:\n  - {id: a, length: 1, elements: 4, section: {EA: 100, GA1: 50, GA2: 60, EI: 1, "
      "GJ: 1}}\n";
  try {
    Verify(ReadSceneString("name: t\n" + beam, "t.yaml"), *MakeSolver("newton-rtr"), {}, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("GA1 = GA2"), std::string::npos) << e.what();
  }
  try {
    Verify(ReadSceneString("name: t\nbeams:\n  - {id: a, length: 1, elements: 4, section: {EA: "
                           "100, GA: 50, EI: 1, GJ: 1}}\nsupport: {type: pivot, axis: [0, 0, 1]}\n",
                           "t.yaml"),
           *MakeSolver("newton-rtr"), {}, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "support") << e.what();
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("torsion pivot"), std::string::npos) << e.what();
  }
}

using jb::testing::Shell;

TEST(Verify, CommandLineExitCodesAndJson) {
  const std::string json = ::testing::TempDir() + "jb_verify_" + std::to_string(::getpid());
  const auto [out, status] = Shell(
      std::string(JB_BINARY) +
      " verify " JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml --elements 8,16 --json " + json);
  EXPECT_EQ(status, 0) << out;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k :
       {"scene", "solver", "kinematics", "extrapolate", "levels", "orders", "passed", "provenance"})
    EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["levels"].size(), 2u);
  for (const char* k : {"elements", "position_error", "rotation_error", "joint_error"})
    EXPECT_TRUE(j["levels"][0].contains(k)) << k;
  for (const char* k : {"position", "rotation", "joints"}) EXPECT_TRUE(j["orders"].contains(k));
  EXPECT_EQ(j["solver"], "ceres-energy");  // the scene's solver: block
  EXPECT_TRUE(j["passed"].get<bool>());
  std::remove(json.c_str());
  // One mesh, or meshes out of order, give no order: bad input, 2.
  for (const char* meshes : {"8", "16,8", "8,8"}) {
    const auto [err, rc] =
        Shell(std::string(JB_BINARY) +
              " verify " JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml --elements " + meshes);
    EXPECT_EQ(rc, 2) << meshes;
    EXPECT_NE(err.find("key '--elements': at least two meshes, in increasing order"),
              std::string::npos)
        << err;
  }
  // A missing file: 2.
  EXPECT_EQ(Shell(std::string(JB_BINARY) + " verify /nonexistent.yaml").second, 2);
}

}  // namespace
}  // namespace jb
