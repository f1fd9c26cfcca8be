// SPDX-License-Identifier: MIT
// Plug-ins (models/plugin.h): the example's cubic-pivot (examples/joint-plugin/cubic_pivot.cc,
// built in this tree as libjb_cubic_pivot.so) registers into the host's joint types, loads
// once per path, and its solutions match independent closed forms; every refusal of the loader
// (a missing file, no entry symbol, another version, another ABI, a register function that
// throws) names the file and what is wrong, in process and as the command line's exit 2.
// Each test runs in its own process (gtest_discover_tests), so registrations do not leak.
#include "models/plugin.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "models/joints/joint_model.h"
#include "models/joints/joint_type.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"

namespace jb {
namespace {

std::string PluginMessage(const std::string& path) {
  try {
    LoadPlugin(path);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

// Whether the plug-in at `path` is among the loaded ones (other tests of the process may have
// loaded others).
bool IsLoaded(const std::string& path) {
  for (const LoadedPlugin& l : LoadedPlugins())
    if (l.path == std::filesystem::weakly_canonical(path).string()) return true;
  return false;
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

struct CliRun {
  int status;
  std::string err;
};

// `jointbench ARGS`: exit status and standard error.
CliRun Jointbench(const std::string& args) {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string err_file = ::testing::TempDir() + "jb_plugin_err_" + (t ? t->name() : "x") +
                               "_" + std::to_string(::getpid()) + ".txt";
  const int rc =
      std::system((std::string(JB_BINARY) + " " + args + " 2>" + err_file + " >/dev/null").c_str());
  std::ifstream in(err_file);
  std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(err_file.c_str());
  return {WEXITSTATUS(rc), err};
}

// A temporary file of this test process.
std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "jb_plugin_" + std::to_string(::getpid()) + "_" + name;
}

// The example scene with its `plugins:` entry pointing at `plugin` (or without it: ""), and
// the tip force replaced by `load` when given.
std::string ExampleScene(const std::string& plugin, const std::string& load = "") {
  std::ifstream in(JB_SOURCE_DIR "/examples/joint-plugin/cubic_pivot.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "plugins: [build/libjointbench_cubic_pivot.so]";
  const size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos) << "the example scene changed";
  text.replace(at, key.size(), plugin.empty() ? "" : "plugins: [" + plugin + "]");
  if (!load.empty()) {
    const std::string force = "{type: tip_force, beam: b2, value: [0, -1.0, 0]}";
    const size_t f = text.find(force);
    EXPECT_NE(f, std::string::npos) << "the example scene changed";
    text.replace(f, force.size(), load);
  }
  return text;
}

std::string WriteScene(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

// joints[0].angle of `jointbench solve SCENE ARGS --json`, and the JSON.
nlohmann::json SolveJson(const std::string& scene, const std::string& args, int expected_status) {
  const std::string json = scene + ".json";
  std::remove(json.c_str());
  const CliRun r = Jointbench("solve " + scene + " " + args + " --json " + json);
  EXPECT_EQ(r.status, expected_status) << r.err;
  std::ifstream in(json);
  if (!in) return {};
  return nlohmann::json::parse(in);
}

// The rigid-link angle of the example: k1 phi + k3 phi^3 = -F L cos(phi), by Newton.
double RigidLinkAngle(double k1, double k3, double F, double L) {
  double phi = 0;
  for (int i = 0; i < 100; ++i) {
    const double f = k1 * phi + k3 * phi * phi * phi + F * L * std::cos(phi);
    const double df = k1 + 3 * k3 * phi * phi - F * L * std::sin(phi);
    phi -= f / df;
  }
  return phi;
}

// The one real root of k1 phi + k3 phi^3 = M (k1 > 0, k3 > 0), Cardano's formula.
double CubicRoot(double k1, double k3, double M) {
  const double p = k1 / k3, q = -M / k3;  // phi^3 + p phi + q = 0
  const double s = std::sqrt(q * q / 4 + p * p * p / 27);
  return std::cbrt(-q / 2 + s) + std::cbrt(-q / 2 - s);
}

TEST(Plugin, ExampleRegistersItsJointTypeOnce) {
  // Another test of this process may have loaded it (the whole binary run in one process).
  const bool loaded = FindJointType("cubic-pivot") != nullptr;
  const size_t before = JointTypes().size(), loaded_before = LoadedPlugins().size();
  LoadPlugin(JB_CUBIC_PIVOT);
  const JointType* t = FindJointType("cubic-pivot");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(JointTypes().size(), before + (loaded ? 0 : 1));
  if (!loaded) EXPECT_EQ(JointTypes().back().name, "cubic-pivot");  // after the built-ins
  size_t index = 0;
  while (JointTypes()[index].name != "cubic-pivot") ++index;
  EXPECT_GE(index, BuiltInJointTypeCount());  // after the built-ins
  EXPECT_EQ(t->draw_kind, "pivot");
  // The same file again, and under another spelling of its path: no-ops.
  LoadPlugin(JB_CUBIC_PIVOT);
  const std::filesystem::path p(JB_CUBIC_PIVOT);
  LoadPlugin((p.parent_path() / "." / p.filename()).string());
  EXPECT_EQ(JointTypes().size(), before + (loaded ? 0 : 1));
  ASSERT_EQ(LoadedPlugins().size(), loaded_before + (loaded ? 0 : 1));
  int entries = 0;
  for (const LoadedPlugin& l : LoadedPlugins()) {
    if (l.name != "cubic-pivot") continue;
    ++entries;
    EXPECT_EQ(l.path, std::filesystem::canonical(JB_CUBIC_PIVOT).string());
  }
  EXPECT_EQ(entries, 1);
  // Its keys are validated as a built-in's.
  const JointSpec spec = MakeJointSpec("cubic-pivot", {{"axis", 1}, {"k1", 1.0}});
  EXPECT_EQ(spec.Number("k3"), 0.0);  // the default
  try {
    MakeJointSpec("cubic-pivot", {{"axis", 1}, {"k1", -1.0}});
    ADD_FAILURE() << "k1 < 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Contains(e.what(), "k1")) << e.what();
  }
}

// The example's analytic gradient against central differences of its potential, and its
// squares against the potential (no moment), at a turned parent frame.
TEST(Plugin, ExampleGradientAndSquaresMatchItsPotential) {
  LoadPlugin(JB_CUBIC_PIVOT);
  const JointSpec spec = MakeJointSpec("cubic-pivot", {{"axis", 1}, {"k1", 1.5}, {"k3", 2.5}});
  const auto model = MakeJointModel(spec, Quat::Identity(), Mat3::Identity());
  const Quat qP = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  const double q_P[4] = {qP.w(), qP.x(), qP.y(), qP.z()};
  TransmittedLoad load;
  load.M_W = Vec3(0.3, -0.7, 1.1);
  const double phi = 0.8;
  double g_omega[3], g_phi;
  const double e = model->PotentialGradient(q_P, &phi, load, g_omega, &g_phi);
  EXPECT_NEAR(e, model->Potential(q_P, &phi, load), 1e-14);
  const double h = 1e-6;
  const double pp = phi + h, pm = phi - h;
  EXPECT_NEAR(
      g_phi, (model->Potential(q_P, &pp, load) - model->Potential(q_P, &pm, load)) / (2 * h), 1e-7);
  for (int i = 0; i < 3; ++i) {  // q <- exp(omega) q
    Vec3 w = Vec3::Zero();
    w[i] = h;
    const Quat a = Quat(Eigen::AngleAxisd(h, w.normalized())) * qP;
    const Quat b = Quat(Eigen::AngleAxisd(-h, w.normalized())) * qP;
    const double qa[4] = {a.w(), a.x(), a.y(), a.z()}, qb[4] = {b.w(), b.x(), b.y(), b.z()};
    EXPECT_NEAR(g_omega[i],
                (model->Potential(qa, &phi, load) - model->Potential(qb, &phi, load)) / (2 * h),
                1e-7)
        << i;
  }
  std::string why;
  EXPECT_FALSE(model->SquaresSupported(load, &why));
  EXPECT_TRUE(Contains(why, "cubic-pivot")) << why;
  const TransmittedLoad none;
  ASSERT_TRUE(model->SquaresSupported(none, &why));
  std::vector<double> r(model->NumSquares());
  model->Squares(q_P, &phi, none, r.data());
  double half = model->SquaresConstant(none);
  for (double x : r) half += 0.5 * x * x;
  EXPECT_NEAR(half, 1.5 * phi * phi / 2 + 2.5 * std::pow(phi, 4) / 4, 1e-14);
  EXPECT_NEAR(model->Potential(q_P, &phi, none), half, 1e-14);
}

// Stiff beams (EI = 1e7) are rigid links to O(F L^2 / EI) = 1e-7: the angle solves
// k1 phi + k3 phi^3 = -F L cos(phi). With `plugins:` (newton-rtr, the scene's) and --plugin
// (ceres-energy, through the sum-of-squares form).
TEST(Plugin, ExampleSolvesTheRigidLinkEquation) {
  const double expected = RigidLinkAngle(1, 2, 1, 1);
  EXPECT_NEAR(expected, -0.5408511785534639, 1e-12);
  const nlohmann::json by_key =
      SolveJson(WriteScene("key.yaml", ExampleScene(JB_CUBIC_PIVOT)), "", 0);
  ASSERT_FALSE(by_key.is_null());
  EXPECT_EQ(by_key["joints"][0]["type"], "cubic-pivot");
  EXPECT_NEAR(by_key["joints"][0]["angle"].get<double>(), expected, 1e-6);
  const nlohmann::json by_flag =
      SolveJson(WriteScene("flag.yaml", ExampleScene("")),
                std::string("--plugin ") + JB_CUBIC_PIVOT + " --solver ceres-energy", 0);
  ASSERT_FALSE(by_flag.is_null());
  EXPECT_NEAR(by_flag["joints"][0]["angle"].get<double>(), expected, 1e-6);
}

// A tip moment M about the pivot axis is transmitted whatever the shape: the angle is the root
// of k1 phi + k3 phi^3 = M for any stiffness and mesh. ceres-energy refuses the scene (exit 2)
// with the joint's reason (no sum-of-squares form with a moment).
TEST(Plugin, ExampleUnderAMomentSolvesTheCubic) {
  const std::string moment = "{type: tip_moment, beam: b2, value: [0, 0, 1.5]}";
  std::string text = ExampleScene(JB_CUBIC_PIVOT, moment);
  const std::string stiff = "EI: 1.0e7, GJ: 1.0e7";  // flexible beams: the angle is the same
  for (size_t at; (at = text.find(stiff)) != std::string::npos;)
    text.replace(at, stiff.size(), "EI: 3, GJ: 3");
  const std::string scene = WriteScene("moment.yaml", text);
  const nlohmann::json j = SolveJson(scene, "--elements 16", 0);
  ASSERT_FALSE(j.is_null());
  EXPECT_NEAR(j["joints"][0]["angle"].get<double>(), CubicRoot(1, 2, 1.5), 1e-8);
  const CliRun c = Jointbench("solve " + scene + " --solver ceres-energy");
  EXPECT_EQ(c.status, 2);  // bad input: the scene has no sum-of-squares form
  EXPECT_TRUE(Contains(c.err, "a cubic-pivot that transmits an end moment")) << c.err;
}

TEST(Plugin, MissingFile) {
  const std::string path = TempPath("nowhere/none.so");
  const std::string m = PluginMessage(path);
  EXPECT_TRUE(Contains(m, "plug-in " + path + ": no such file")) << m;
  const CliRun r = Jointbench("joints --plugin " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(Contains(r.err, path + ": no such file")) << r.err;
  // From a scene: relative to its folder, at the key's line.
  const std::string scene = WriteScene("missing.yaml", ExampleScene("none.so"));
  const CliRun s = Jointbench("solve " + scene);
  EXPECT_EQ(s.status, 2);
  const std::string resolved = (std::filesystem::path(scene).parent_path() / "none.so").string();
  EXPECT_TRUE(
      Contains(s.err, scene + ":8: key 'plugins[0]': plug-in " + resolved + ": no such file"))
      << s.err;
}

TEST(Plugin, NotASharedObject) {
  const std::string path = WriteScene("text.so", "not an ELF file\n");
  const std::string m = PluginMessage(path);
  EXPECT_TRUE(Contains(m, "plug-in " + path + ": cannot be loaded: ")) << m;
}

TEST(Plugin, MissingEntrySymbol) {
  const std::string m = PluginMessage(JB_PLUGIN_NO_ENTRY);
  EXPECT_TRUE(Contains(
      m, std::string("plug-in ") + JB_PLUGIN_NO_ENTRY + ": has no entry symbol jointbench_plugin"))
      << m;
  const CliRun r = Jointbench(std::string("solve x.yaml --plugin ") + JB_PLUGIN_NO_ENTRY);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(Contains(r.err, "has no entry symbol jointbench_plugin")) << r.err;
}

TEST(Plugin, OtherVersion) {
  const std::string m = PluginMessage(JB_PLUGIN_OTHER_VERSION);
  EXPECT_TRUE(Contains(m, std::string("plug-in ") + JB_PLUGIN_OTHER_VERSION +
                              ": built for jointbench 0.0.1-other, this is jointbench " +
                              HostVersion()))
      << m;
  EXPECT_FALSE(IsLoaded(JB_PLUGIN_OTHER_VERSION));
  const CliRun r = Jointbench(std::string("critical x.yaml --plugin ") + JB_PLUGIN_OTHER_VERSION);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(Contains(r.err, "built for jointbench 0.0.1-other")) << r.err;
}

TEST(Plugin, OtherAbi) {
  const std::string m = PluginMessage(JB_PLUGIN_OTHER_ABI);
  EXPECT_TRUE(Contains(m, std::string("plug-in ") + JB_PLUGIN_OTHER_ABI +
                              ": built with other ABI-relevant options: "))
      << m;
  EXPECT_TRUE(Contains(m, std::string("march: the plug-in's '") + JB_OTHER_MARCH +
                              "', this jointbench's '" + JB_MARCH + "'"))
      << m;
  EXPECT_FALSE(IsLoaded(JB_PLUGIN_OTHER_ABI));
  const CliRun r =
      Jointbench(std::string("path x.yaml --to 1 --steps 1 --plugin=") + JB_PLUGIN_OTHER_ABI);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(Contains(r.err, "built with other ABI-relevant options")) << r.err;
}

TEST(Plugin, AbiDifferenceNamesEachField) {
  EXPECT_EQ(AbiDifference(HostPluginAbi(), HostPluginAbi()), "");
  EXPECT_EQ(AbiDifference("compiler=gcc 12;c++=202002L;eigen_align=16/16",
                          "compiler=gcc 13;c++=202002L;eigen_align=32/32"),
            "compiler: the plug-in's 'gcc 12', this jointbench's 'gcc 13'; eigen_align: the "
            "plug-in's '16/16', this jointbench's '32/32'");
  EXPECT_EQ(AbiDifference("a=1;b=2", "a=1;c=3"),
            "c: the plug-in's none, this jointbench's '3'; b: the plug-in's '2', this "
            "jointbench's none");
  // The host's string holds every field the check is about.
  for (const char* f :
       {"compiler=", ";c++=", ";march=", ";isa=", ";eigen_align=", ";glibcxx", ";layout="})
    EXPECT_TRUE(Contains(HostPluginAbi(), f)) << HostPluginAbi();
}

TEST(Plugin, RegisterFailureIsReported) {
  const std::string m = PluginMessage(JB_PLUGIN_DUPLICATE);
  EXPECT_TRUE(Contains(m, std::string("plug-in ") + JB_PLUGIN_DUPLICATE +
                              ": registering 'duplicate' failed: RegisterJointType(\"pivot\"): "
                              "the type is registered"))
      << m;
}

TEST(Plugin, RegisterJointTypeChecksTheDeclaration) {
  JointType t = *FindJointType("pivot");
  t.name = "pivot-2";
  RegisterJointType(t);
  EXPECT_NE(FindJointType("pivot-2"), nullptr);
  EXPECT_EQ(JointTypeNames().back(), "pivot-2");
  auto message = [](const JointType& bad) -> std::string {
    try {
      RegisterJointType(bad);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(t), "RegisterJointType(\"pivot-2\"): the type is registered");
  JointType other = t;
  other.name = "pivot-3";
  other.draw_kind = "spiral";
  EXPECT_TRUE(Contains(message(other), "draw_kind 'spiral'"));
  other.draw_kind = "pivot";
  other.make = nullptr;
  EXPECT_TRUE(Contains(message(other), "has no `make`"));
  other = t;
  other.name = "pivot-3";
  other.keys.push_back(other.keys[0]);
  EXPECT_TRUE(Contains(message(other), "key 'axis' is declared twice"));
  EXPECT_EQ(FindJointType("pivot-3"), nullptr);
}

// A solver plug-in: --plugin is loaded before the flags are made, so its option is a flag.
TEST(Plugin, SolverPluginAndItsFlag) {
  const std::string scene = JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml";
  const std::string plugin = std::string("--plugin ") + JB_PLUGIN_SOLVER;
  const nlohmann::json j =
      SolveJson(TempPath("two_link.yaml"), "", 2);  // no such scene file: bad input, no JSON
  EXPECT_TRUE(j.is_null());
  std::filesystem::copy_file(scene, TempPath("two_link.yaml"),
                             std::filesystem::copy_options::overwrite_existing);
  const nlohmann::json r = SolveJson(
      TempPath("two_link.yaml"), plugin + " --solver restarted-newton --passes 2 --elements 8", 0);
  ASSERT_FALSE(r.is_null());
  EXPECT_EQ(r["solver"]["name"], "restarted-newton");
  EXPECT_EQ(r["solver"]["status"], "converged");
  // Without the plug-in, neither the solver nor its flag exists.
  const CliRun no = Jointbench("solve " + scene + " --solver restarted-newton --passes 2");
  EXPECT_EQ(no.status, 2);
  EXPECT_TRUE(Contains(no.err, "--passes")) << no.err;
}

// A suite's `plugins:` and its scenes' own are loaded when the suite is read.
TEST(Plugin, SuiteRunsAPluginScene) {
  const std::string scene = WriteScene("suite_scene.yaml", ExampleScene(JB_CUBIC_PIVOT));
  const std::string suite =
      WriteScene("suite.yaml", "name: p\nscenes: [" + scene +
                                   "]\nsolvers: [newton-rtr]\nmeshes: [4]\ntolerances: [1.0e-8]\n");
  const std::string out = TempPath("suite_out");
  std::filesystem::remove_all(out);
  const CliRun r = Jointbench("run " + suite + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out + "/runs.csv");
  std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(Contains(csv, "converged")) << csv;
  std::filesystem::remove_all(out);
  // And a suite's own `plugins:` with a bad entry fails at its line.
  const std::string bad = WriteScene("bad_suite.yaml",
                                     "name: p\nplugins: [none.so]\ncases: [euler-column]\n"
                                     "meshes: [4]\ntolerances: [1.0e-8]\n");
  const CliRun b = Jointbench("run " + bad + " --out " + out);
  EXPECT_EQ(b.status, 2);
  EXPECT_TRUE(Contains(b.err, bad + ":2: key 'plugins[0]': plug-in ")) << b.err;
}

}  // namespace
}  // namespace jb
