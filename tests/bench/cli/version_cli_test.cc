// SPDX-License-Identifier: MIT
// Provenance (bench/harness/build_info.h): `jointbench --version` prints the project version,
// the git revision the binary was built from and whether the tree was dirty; the revision is a
// commit of this repository (checked with git itself); solve --json, critical --json and
// run.json carry the same values under "provenance", with the build type, compiler, flags,
// machine and date.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/harness/build_info.h"
#include "tests/support/shell.h"

namespace jb {
namespace {

using jb::testing::Shell;

void ExpectProvenance(const nlohmann::json& p) {
  for (const char* k :
       {"version", "revision", "dirty", "build_type", "compiler", "flags", "machine", "date"})
    EXPECT_TRUE(p.contains(k)) << k << " in " << p.dump();
  EXPECT_EQ(p.at("version"), JB_VERSION);
  EXPECT_EQ(p.at("revision"), BuildRevision());
  EXPECT_EQ(p.at("dirty"), BuildDirty());
  EXPECT_EQ(p.at("build_type"), JB_BUILD_TYPE);
  EXPECT_EQ(p.at("date").get<std::string>().size(), 20u);  // 2026-12-17T11:32:50Z
}

TEST(Version, PrintsTheVersionAndTheCommitItWasBuiltFrom) {
  const auto [out, status] = Shell(std::string(JB_BINARY) + " --version");
  ASSERT_EQ(status, 0);
  // In the build tree the scripts and data are the source tree's (bench/harness/data_files.h;
  // tests/plugin/install_test.sh checks the installed share/jointbench).
  EXPECT_EQ(out, VersionLine() + "\ndata: " + JB_SOURCE_DIR + "\n");
  EXPECT_EQ(out.rfind(std::string("jointbench ") + JB_VERSION + " (revision ", 0), 0u) << out;
  const std::string rev = BuildRevision();
  const bool git =
      Shell(std::string("git -C '") + JB_SOURCE_DIR + "' rev-parse HEAD 2>/dev/null").second == 0;
  if (!git) {
    EXPECT_EQ(rev, "unknown");
    return;
  }
  ASSERT_EQ(rev.size(), 40u) << rev;
  EXPECT_EQ(rev.find_first_not_of("0123456789abcdef"), std::string::npos) << rev;
  EXPECT_EQ(Shell(std::string("git -C '") + JB_SOURCE_DIR + "' cat-file -e " + rev +
                  "^{commit} 2>/dev/null")
                .second,
            0)
      << rev << " is not a commit of " << JB_SOURCE_DIR;
}

TEST(Version, EveryJsonOutputCarriesTheProvenance) {
  const std::string dir = ::testing::TempDir() + "jb_provenance_" + std::to_string(::getpid());
  const std::string scene = std::string(JB_SOURCE_DIR) + "/data/scenes/euler_column.yaml";
  ASSERT_EQ(
      Shell(std::string(JB_BINARY) + " solve " + scene + " --json " + dir + "_solve.json 2>&1")
          .second,
      0);
  ASSERT_EQ(Shell(std::string(JB_BINARY) + " critical " + scene + " --json " + dir +
                  "_critical.json 2>&1")
                .second,
            0);
  ASSERT_EQ(Shell(std::string(JB_BINARY) + " path " + scene + " --to 0.5 --steps 2 --csv " + dir +
                  "_path.csv 2>&1")
                .second,
            0);
  std::remove((dir + "_path.csv").c_str());
  for (const char* what : {"_solve.json", "_critical.json", "_path.csv.json"}) {
    std::ifstream in(dir + what);
    const nlohmann::json j = nlohmann::json::parse(in);
    SCOPED_TRACE(what);
    ExpectProvenance(j.at("provenance"));
    std::remove((dir + what).c_str());
  }
  ExpectProvenance(Provenance());
}

}  // namespace
}  // namespace jb
