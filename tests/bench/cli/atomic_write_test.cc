// SPDX-License-Identifier: MIT
// Outputs are written atomically: `path --csv OUT` and `merge --force OUT` killed (SIGKILL) in
// the middle of writing leave the previous file at OUT byte for byte. The kill is placed by
// tests/support/write_stall.cc: the process stops inside its first write() into the output
// folder, half of the bytes written, and is killed there (no timing: the test waits for that
// event). A writer that wrote OUT in place would leave it truncated or cut; the control test
// shows that this harness sees exactly that (a shell redirect into OUT, killed the same way).
// The figures of paper/ are tested the same way in tests/python/test_atomic_writes.py.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/bench/harness/runs_files.h"
#include "tests/support/stalled_process.h"

namespace jb {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::ReadText;
using testing::StalledProcess;
using testing::WriteText;

const std::string kScene = JB_SOURCE_DIR "/data/scenes/two_link_pivot.yaml";

// Runs argv with the stall in `dir`, waits until it is inside its first write there, kills it,
// and returns its wait status. `files` (in dir) must then hold what they held before.
void KillMidWriteAndExpectUnchanged(const std::vector<std::string>& argv, const std::string& dir,
                                    const std::vector<std::string>& files) {
  std::vector<std::string> before;
  for (const std::string& f : files) before.push_back(ReadText(dir + "/" + f));
  const std::string marker = dir + ".stalled";
  StalledProcess p(argv, dir + "/", 0, marker);
  ASSERT_TRUE(p.WaitForStall()) << "the writer never wrote into " << dir << ": " << p.Describe();
  p.KillGroup(SIGKILL);
  const int status = p.Reap();
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << p.Describe();
  for (size_t i = 0; i < files.size(); ++i)
    EXPECT_EQ(ReadText(dir + "/" + files[i]), before[i])
        << files[i] << " changed: the writer was killed in the middle of writing it in place";
  // The killed write went somewhere in dir: a temporary file, left behind by the kill.
  bool partial = false;
  for (const auto& e : fs::directory_iterator(dir))
    if (std::find(files.begin(), files.end(), e.path().filename().string()) == files.end())
      partial = true;
  EXPECT_TRUE(partial) << "no temporary file in " << dir << ": where did the write go?";
}

TEST(AtomicWrite, PathCsvKilledMidWriteLeavesThePreviousFile) {
  const std::string dir = FreshDir("path");
  const std::vector<std::string> argv = {
      JB_BINARY,    "path", kScene,     "--to",       "2",     "--steps",        "4",
      "--elements", "8",    "--solver", "newton-rtr", "--csv", dir + "/path.csv"};
  // The previous file: a complete run of the same command.
  const std::string cmd = std::string(JB_BINARY) + " path " + kScene +
                          " --to 2 --steps 4 --elements 8 --solver newton-rtr --csv " + dir +
                          "/path.csv >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_GT(ReadText(dir + "/path.csv").size(), 100u);
  KillMidWriteAndExpectUnchanged(argv, dir, {"path.csv"});
}

TEST(AtomicWrite, MergeKilledMidWriteLeavesThePreviousFiles) {
  using testing::Row;
  const std::string a = testing::WriteRuns(FreshDir("shard-0"), {Row("roll_up", 8, 0, 1e-4)});
  const std::string b = testing::WriteRuns(FreshDir("shard-1"), {Row("roll_up", 16, 1, 2e-5)});
  WriteText(a + "/run.json", nlohmann::json{{"shard", 0}}.dump());
  WriteText(b + "/run.json", nlohmann::json{{"shard", 1}}.dump());
  const std::string out = FreshDir("merged");
  // The previous merge (of other shards) at OUT; --force replaces it.
  testing::WriteRuns(out, {Row("euler", 8, 0, 1e-3), Row("euler", 16, 1, 3e-4)});
  WriteText(out + "/run.json", "{\"merged_from\": [\"old\"]}\n");
  KillMidWriteAndExpectUnchanged({JB_BINARY, "merge", "--force", out, a, b}, out,
                                 {"runs.csv", "run.json"});
}

// The control: the same kill on a writer that writes OUT in place is seen. Without it the tests
// above could pass for a harness that never kills anything mid-write.
TEST(AtomicWrite, ControlAnInPlaceWriterKilledMidWriteIsSeen) {
  const std::string dir = FreshDir("control");
  WriteText(dir + "/out.txt", "previous contents\n");
  StalledProcess p(
      {"/bin/sh", "-c", "printf 'new contents, longer than before\\n' > " + dir + "/out.txt"},
      dir + "/", 0, dir + ".stalled");
  ASSERT_TRUE(p.WaitForStall()) << p.Describe();
  p.KillGroup(SIGKILL);
  p.Reap();
  const std::string after = ReadText(dir + "/out.txt");
  EXPECT_NE(after, "previous contents\n");
  EXPECT_EQ(after, "new contents, lo");  // cut in the middle of its write
}

}  // namespace
}  // namespace jb
