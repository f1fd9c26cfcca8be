// SPDX-License-Identifier: MIT
// `jointbench merge` (bench/harness/merge.h): the union of the shards sorted by index, identical
// duplicates once, conflicting duplicates and mixed suites refused, OUT untouched on bad input;
// the merged run.json has its format_version, and summary.txt and summary.json are those of the
// merged rows.
#include "bench/harness/merge.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bench/harness/run_record.h"
#include "bench/harness/summary.h"
#include "tests/bench/harness/runs_files.h"

namespace jb {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::Row;
using testing::WriteRuns;

// A shard folder: runs.csv with `rows` and a run.json naming the shard.
std::string Shard(const std::string& leaf, const std::vector<RunRow>& rows) {
  const std::string dir = WriteRuns(FreshDir(leaf), rows);
  testing::WriteText(dir + "/run.json", nlohmann::json{{"shard", leaf}, {"git", "abc"}}.dump());
  return dir;
}

struct Outcome {
  int status;
  std::string out, err;
};

Outcome Merge(const std::string& out_dir, const std::vector<std::string>& shards,
              bool force = false) {
  std::ostringstream out, err;
  MergeOptions o;
  o.force = force;
  const int status = RunMerge(out_dir, shards, o, out, err);
  return {status, out.str(), err.str()};
}

std::vector<int> Indices(const std::vector<RunRow>& rows) {
  std::vector<int> v;
  for (const RunRow& r : rows) v.push_back(r.index);
  return v;
}

TEST(Merge, JoinsTwoShardsIntoTheUnionSortedByIndex) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 32, 2, 6e-6),
                                          Row("euler", 8, 4, 1e-3)});
  const std::string b = Shard("shard-1", {Row("roll_up", 16, 1, 2e-5), Row("euler", 16, 3, 3e-4)});
  const std::string out = FreshDir("merged") + "/out";  // absent: created
  const Outcome r = Merge(out, {b, a});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no index gap
  EXPECT_NE(r.out.find("merged 2 shards: 5 rows"), std::string::npos) << r.out;
  const std::vector<RunRow> rows = ReadRunsCsv(out + "/runs.csv");
  EXPECT_EQ(Indices(rows), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(rows[3].case_name, "euler");
  EXPECT_EQ(rows[3].elements, 16);
  EXPECT_DOUBLE_EQ(rows[3].error, 3e-4);

  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(out + "/run.json"));
  EXPECT_EQ(j["format_version"], kRunRecordFormatVersion);
  EXPECT_EQ(j["merged_from"], (nlohmann::json{b, a}));
  ASSERT_EQ(j["shards"].size(), 2u);
  EXPECT_EQ(j["shards"][0]["shard"], "shard-1");
  EXPECT_EQ(j["shards"][1]["shard"], "shard-0");
  EXPECT_FALSE(fs::exists(out + "/runs.csv.tmp"));
  EXPECT_FALSE(fs::exists(out + "/run.json.tmp"));

  // The summary of all five rows, not of either shard: roll_up at N = 8, 16, 32 from both.
  const nlohmann::json s = nlohmann::json::parse(testing::ReadText(out + "/summary.json"));
  EXPECT_EQ(s, SummaryJson(Summarize(rows)));
  EXPECT_EQ(s["source"]["rows"], 5);
  EXPECT_EQ(s["cases"][0]["case"], "roll_up");
  EXPECT_EQ(s["cases"][0]["orders"][0]["n_max"], 32);
  EXPECT_EQ(testing::ReadText(out + "/summary.txt"), SummaryTable(rows));
}

TEST(Merge, KeepsIdenticalDuplicatesOnce) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 16, 1, 2e-5)});
  // The same run 1 computed again (another machine: other times), and run 2.
  RunRow again = Row("roll_up", 16, 1, 2e-5, "converged", 7.5);
  again.jobs = 4;
  const std::string b = Shard("shard-1", {again, Row("roll_up", 32, 2, 6e-6)});
  const std::string out = FreshDir("merged");
  const Outcome r = Merge(out, {a, b});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1 identical duplicates kept once"), std::string::npos) << r.out;
  const std::vector<RunRow> rows = ReadRunsCsv(out + "/runs.csv");
  EXPECT_EQ(Indices(rows), (std::vector<int>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(rows[1].wall_seconds, 1.0);  // the first shard's row is the one kept
}

TEST(Merge, RejectsConflictingDuplicates) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 16, 1, 2e-5)});
  const std::string b =
      Shard("shard-1", {Row("roll_up", 16, 1, 2.5e-5), Row("roll_up", 32, 2, 6e-6)});
  const std::string out = FreshDir("merged") + "/out";
  const Outcome r = Merge(out, {a, b});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind(b + "/runs.csv:2: key 'error':", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(a + "/runs.csv:3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written on bad input";

  // A status disagreement is a conflict too.
  const std::string c = Shard("shard-2", {Row("roll_up", 16, 1, 2e-5, "max_iterations")});
  EXPECT_NE(Merge(out, {a, c}).err.find("key 'status'"), std::string::npos);
}

TEST(Merge, RejectsShardsOfDifferentSuites) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4)});
  const std::string b = Shard("shard-1", {Row("euler", 8, 0, 1e-3)});  // another run at index 0
  const Outcome r = Merge(FreshDir("merged"), {a, b});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("key 'index'"), std::string::npos) << r.err;
}

TEST(Merge, RefusesANonEmptyOutUnlessForced) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4)});
  const std::string out = FreshDir("merged");
  testing::WriteText(out + "/notes.txt", "keep me");
  Outcome r = Merge(out, {a});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/runs.csv"));
  r = Merge(out, {a}, /*force=*/true);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadRunsCsv(out + "/runs.csv").size(), 1u);
  EXPECT_EQ(testing::ReadText(out + "/notes.txt"), "keep me");
  EXPECT_EQ(Merge(a, {a}, true).status, 2);  // never into a shard
}

TEST(Merge, BadShardsExitTwoWithFileAndLine) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4)});
  const std::string no_json = WriteRuns(FreshDir("shard-1"), {Row("roll_up", 16, 1, 2e-5)});
  Outcome r = Merge(FreshDir("m1"), {a, no_json});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(no_json + "/run.json:0:"), std::string::npos) << r.err;

  testing::WriteText(no_json + "/run.json", "{\n  \"git\": \"abc\",\n  oops\n}\n");
  r = Merge(FreshDir("m2"), {a, no_json});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(no_json + "/run.json:3:"), std::string::npos) << r.err;

  r = Merge(FreshDir("m3"), {a, FreshDir("gone") + "/nothing"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("key 'SHARD_DIR'"), std::string::npos) << r.err;
}

TEST(Merge, WarnsAboutIndicesInNoShard) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4), Row("roll_up", 32, 3, 6e-6)});
  const Outcome r = Merge(FreshDir("merged"), {a});
  EXPECT_EQ(r.status, 0) << r.err;  // a warning, not a failure: compare reports missing rows
  EXPECT_NE(r.err.find("warning: 2 indices"), std::string::npos) << r.err;
}

TEST(MergeCli, ExitStatusFollowsTheContract) {
  const std::string a = Shard("shard-0", {Row("roll_up", 8, 0, 1e-4)});
  const std::string b = Shard("shard-1", {Row("roll_up", 8, 0, 2e-4)});
  const std::string out = FreshDir("merged");
  const auto run = [](const std::string& args) {
    const std::string cmd = std::string(JB_BINARY) + " merge " + args + " >/dev/null 2>&1";
    return WEXITSTATUS(std::system(cmd.c_str()));
  };
  EXPECT_EQ(run(out + "/ok " + a), 0);
  EXPECT_TRUE(fs::exists(out + "/ok/runs.csv"));
  EXPECT_EQ(run(out + "/ok " + a), 2);  // not empty any more
  EXPECT_EQ(run(out + "/ok " + a + " --force"), 0);
  EXPECT_EQ(run(out + "/bad " + a + " " + b), 2);
  EXPECT_EQ(run(out + "/none"), 2);  // no shard
}

}  // namespace
}  // namespace jb
