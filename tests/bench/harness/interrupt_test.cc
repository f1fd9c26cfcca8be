// SPDX-License-Identifier: MIT
// Nothing lost: a `jointbench run` stopped by SIGTERM or SIGINT (sent by this test while the run
// is held inside the write of a row) exits 130 and leaves a runs.csv that reads back; `--resume`
// completes it, and the accuracy columns of every row equal those of an uninterrupted run. A
// runs.csv whose last line was cut mid-write is resumed without gluing the next row onto the
// fragment.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "bench/harness/run_row.h"
#include "tests/support/stalled_process.h"

namespace jb {
namespace {

const char kSuite[] = R"(name: interrupt
cases: [pure-bending-quarter, cantilever-tip-load-1]
solvers: [ceres-energy, newton-rtr]
meshes: [8, 16, 32, 64, 128, 256]
tolerances: [1.0e-6, 1.0e-8, 1.0e-10]
repetitions: 3
max_seconds: 1.0e+6
)";
// max_seconds: no time cap (the suite default is 30 s a run), so that the iteration caps alone
// decide each row, and the rows of the interrupted and the full run are equal on any load.

std::string Dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "jb_interrupt_" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

int Shell(const std::string& cmd) {
  const int rc = std::system(("/bin/sh -c '" + cmd + "'").c_str());
  return WEXITSTATUS(rc);
}

void ExpectSameAccuracy(const std::vector<RunRow>& got, const std::vector<RunRow>& want) {
  ASSERT_EQ(got.size(), want.size());
  std::map<std::string, const RunRow*> by_key;
  for (const RunRow& r : want) by_key[r.Key()] = &r;
  for (const RunRow& r : got) {
    ASSERT_TRUE(by_key.count(r.Key())) << r.Key();
    const RunRow& w = *by_key[r.Key()];
    EXPECT_EQ(r.status, w.status) << r.Key();
    EXPECT_EQ(r.iterations, w.iterations) << r.Key();
    EXPECT_EQ(r.error, w.error) << r.Key();
    EXPECT_EQ(r.residual, w.residual) << r.Key();
  }
}

TEST(Interrupt, SignalLeavesAValidCsvThatResumeCompletes) {
  const std::string base = Dir("suite");
  const std::string suite = base + "/suite.yaml";
  std::ofstream(suite) << kSuite;
  const std::string exe = JB_BINARY;
  const std::string full = base + "/full";
  ASSERT_EQ(Shell(exe + " run " + suite + " --out " + full + " >/dev/null 2>&1"), 0);
  const std::vector<RunRow> want = ReadRunsCsv(full + "/runs.csv");
  for (const int sig : {SIGTERM, SIGINT}) {
    const std::string name = sig == SIGTERM ? "TERM" : "INT";
    const std::string out = base + "/cut_" + name;
    // The run stops inside the write of its fourth row (header and three rows written before,
    // tests/support/write_stall.cc); the signal reaches it there, in the middle of the suite
    // whatever the machine's speed. The handler runs in the writing thread; the row completes.
    testing::StalledProcess p({exe, "run", suite, "--out", out}, out + "/runs.csv", 4,
                              base + "/stalled_" + name);
    ASSERT_TRUE(p.WaitForStall()) << name << ": " << p.Describe();
    ASSERT_TRUE(p.SignalStalledThread(sig)) << name;
    const int status = p.Reap();
    ASSERT_TRUE(WIFEXITED(status)) << name << ": " << p.Describe();
    EXPECT_EQ(WEXITSTATUS(status), 130) << name;
    const std::vector<RunRow> partial = ReadRunsCsv(out + "/runs.csv");  // reads back
    EXPECT_EQ(partial.size(), 4u) << name;  // one job: the stalled row was the last
    EXPECT_LT(partial.size(), want.size()) << name;
    ASSERT_EQ(Shell(exe + " run " + suite + " --resume " + out + " >/dev/null 2>&1"), 0) << name;
    ExpectSameAccuracy(ReadRunsCsv(out + "/runs.csv"), want);
  }
}

TEST(Interrupt, ResumeAfterATruncatedLastLine) {
  const std::string base = Dir("truncated");
  const std::string suite = base + "/suite.yaml";
  std::ofstream(suite) << R"(name: truncated
cases: [pure-bending-quarter]
solvers: [newton-rtr]
meshes: [8, 16, 32]
tolerances: [1.0e-6, 1.0e-8]
)";
  const std::string exe = JB_BINARY;
  const std::string out = base + "/out";
  ASSERT_EQ(Shell(exe + " run " + suite + " --out " + out + " >/dev/null 2>&1"), 0);
  const std::vector<RunRow> want = ReadRunsCsv(out + "/runs.csv");
  // Cut the file in the middle of its fourth data row: three rows and a fragment remain.
  std::ifstream in(out + "/runs.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  size_t at = 0;
  for (int line = 0; line < 4; ++line) at = text.find('\n', at) + 1;
  std::ofstream(out + "/runs.csv", std::ios::trunc) << text.substr(0, at + 20);
  EXPECT_EQ(ReadRunsCsv(out + "/runs.csv").size(), 3u);  // the fragment is skipped on read
  ASSERT_EQ(Shell(exe + " run " + suite + " --resume " + out + " >/dev/null 2>&1"), 0);
  ExpectSameAccuracy(ReadRunsCsv(out + "/runs.csv"), want);
}

}  // namespace
}  // namespace jb
