// SPDX-License-Identifier: MIT
// `jointbench joints` lists every registered joint type with its keys, and `solve --json` of a
// scene with a universal joint writes its state and drawing hints beside the contract keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "models/joints/joint_type.h"

namespace jb {
namespace {

// Standard output and exit status of `jointbench ARGS`.
std::pair<std::string, int> Jointbench(const std::string& args) {
  const std::string cmd = std::string(JB_BINARY) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  return {out, WEXITSTATUS(status)};
}

TEST(JointsCommand, ListsEveryRegisteredTypeWithItsKeys) {
  const auto [out, status] = Jointbench("joints");
  ASSERT_EQ(status, 0);
  size_t at = 0;
  // The command's process has the built-ins only; this one may have registered more.
  for (size_t i = 0; i < BuiltInJointTypeCount(); ++i) {
    const JointType& t = JointTypes()[i];
    const size_t p = out.find("\n" + t.name + "\n    " + t.doc + "\n");
    ASSERT_NE(out.find(t.name + "\n    " + t.doc + "\n"), std::string::npos) << t.name;
    if (p != std::string::npos) {
      EXPECT_GE(p, at) << t.name << " out of registration order";
      at = p;
    }
    for (const JointKey& k : t.keys) {
      // One line per key: name, type, default, meaning.
      const size_t line = out.find("    " + k.name + " ", at);
      ASSERT_NE(line, std::string::npos) << t.name << "." << k.name;
      const std::string text = out.substr(line, out.find('\n', line) - line);
      for (const std::string& part : {KeyTypeText(k), KeyDefaultText(k), k.doc})
        EXPECT_NE(text.find(part), std::string::npos) << text;
    }
  }
  EXPECT_NE(out.find("axes   pair [i, j] of director indices 1..3, i != j  required"),
            std::string::npos)
      << out;
}

TEST(JointsCommand, SolveJsonOfAUniversalJoint) {
  const std::string scene = ::testing::TempDir() + "jb_universal_scene.yaml";
  const std::string json = ::testing::TempDir() + "jb_universal_scene.json";
  std::ofstream(scene) << "name: cross\nbeams:\n"
                          "  - {id: b1, length: 1, elements: 4, direction: [1, 0, 0],\n"
                          "     section: {EA: 1.0e4, GA: 1.0e4, EI: 1, GJ: 1}}\n"
                          "  - {id: b2, length: 1, elements: 4, rotation: identity,\n"
                          "     section: {EA: 1.0e4, GA: 1.0e4, EI: 1, GJ: 1}}\n"
                          "joints:\n"
                          "  - {type: universal, axes: [1, 2], kappa: [0.8, 1.5], law: linear}\n"
                          "loads:\n  - {type: tip_force, beam: b2, value: [0.2, -0.6, 0.5]}\n";
  std::remove(json.c_str());
  ASSERT_EQ(Jointbench("solve " + scene + " --json " + json).second, 0);
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in)["joints"][0];
  EXPECT_EQ(j["type"], "universal");
  for (const char* k : {"angle", "slide", "at_bound", "angle1", "angle2", "draw"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_LT(j["angle1"].get<double>(), -0.1);  // about d_1 = z, the force's -y part
  EXPECT_GT(j["angle2"].get<double>(), 0.1);
  EXPECT_EQ(j["draw"]["kind"], "cross");
  EXPECT_EQ(j["draw"]["axes"].size(), 2u);
  // The shooting reference crosses a universal joint: the scene's error is a number.
  const std::string suite = ::testing::TempDir() + "jb_universal_suite.yaml";
  std::ofstream(suite) << "name: s\nscenes: [" << scene << "]\nsolvers: [newton-rtr]\n"
                       << "meshes: [4]\ntolerances: [1.0e-8]\nscene_reference: shooting\n";
  const std::string out = ::testing::TempDir() + "jb_universal_run";
  std::filesystem::remove_all(out);
  ASSERT_EQ(Jointbench("run " + suite + " --out " + out).second, 0);
  std::ifstream rows(out + "/runs.csv");
  std::string header, row;
  std::getline(rows, header);
  std::getline(rows, row);
  EXPECT_NE(row.find(",newton-rtr,4,1e-08,converged,"), std::string::npos) << row;
  std::vector<std::string> cols;
  for (std::stringstream ss(row); std::getline(ss, header, ',');) cols.push_back(header);
  ASSERT_GT(cols.size(), 8u) << row;
  const double error = std::stod(cols[7]);  // column 8: the error against the reference
  EXPECT_TRUE(std::isfinite(error)) << row;
  EXPECT_GT(error, 0.0) << row;  // N = 4 on elastic links: a mesh error
  EXPECT_LT(error, 0.05) << row;
}

}  // namespace
}  // namespace jb
