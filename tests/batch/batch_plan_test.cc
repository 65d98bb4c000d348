#include "tools/batch/batch_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/batch/test_util.h"
#include "tools/batch/merge.h"
#include "tools/batch/scheduler_local.h"

namespace shoal::batch {
namespace {

using ::testing::HasSubstr;
using testing::ParseToml;
using testing::ReadText;
using testing::TempDir;
using testing::WriteText;

const std::string kSweep = R"(# a small sweep
[simulation]
seed = 3
[tank]
water_conductivity = 0.05
size = [0.6, 0.3, 0.3]

[sweep]
replicates = 2
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02, 0.03]
)";

// Marks run `position` of `plan` as finished the way a completed `shoal run` leaves its
// folder (summary.json, then the batch's run.json), with a metric that depends on the index.
void FinishRun(BatchPlan& plan, size_t position) {
  RunRecord& r = plan.manifest.runs[position];
  const auto dir = plan.results_dir / "runs" / r.dir;
  WriteText(dir / "summary.json", "{\"status\": \"complete\", \"devices\": {\"D1\": {\"period\": " +
                                      std::to_string(r.index % 3 + 1) + "}}}");
  r.status = RunStatus::kComplete;
  WriteRunRecord(dir, r);
}

TEST(PlanBatch, SyntaxErrorCitesLineAndColumn) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", "[tank]\nwater_conductivity = = 1\n");
  try {
    PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sweep.toml:2:"));
    EXPECT_THAT(e.what(), HasSubstr("TOML syntax error"));
  }
}

TEST(PlanBatch, TypoFailsBeforeAnythingIsWritten) {
  TempDir tmp;
  std::string text = kSweep;
  text.replace(text.find("\"tank.water_conductivity\""), 25, "\"tank.water_conductivty\"");
  WriteText(tmp.path() / "sweep.toml", text);
  EXPECT_THROW(PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "out"));
}

TEST(PlanBatch, InvalidPointSceneNamesThePointAndTheParameter) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", kSweep);
  auto validator = [](const std::string& text, const std::string&) {
    if (ParseToml(text)["tank"]["water_conductivity"].value_or(0.0) > 0.025) {
      throw InputError(SourceLocation{"scene", 5, 22}, "water_conductivity too high");
    }
  };
  try {
    PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, validator);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("sweep.toml:11:8: sweep point 4: tank.water_conductivity = 0.03"));
    EXPECT_THAT(e.what(), HasSubstr("water_conductivity too high"));
  }
}

TEST(PlanBatch, ShardKeepsEveryNthRun) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", kSweep);
  const BatchPlan plan =
      PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{1, 4}, nullptr);
  ASSERT_EQ(plan.manifest.runs.size(), 2u);  // of 6 runs: indices 1 and 5
  EXPECT_EQ(plan.manifest.runs[0].index, 1u);
  EXPECT_EQ(plan.manifest.runs[1].index, 5u);
  EXPECT_EQ(plan.manifest.num_points, 6u);
}

TEST(PlanBatch, ResumeSkipsRunsFinishedForTheSameScene) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", kSweep);
  BatchPlan first = PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr);
  EXPECT_EQ(first.pending.size(), 6u);
  FinishRun(first, 0);
  FinishRun(first, 3);
  // Run 4 was running when the batch died: its record says "running".
  RunRecord running = first.manifest.runs[4];
  running.status = RunStatus::kRunning;
  WriteRunRecord(first.results_dir / "runs" / running.dir, running);

  const BatchPlan second =
      PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr);
  EXPECT_EQ(second.pending, (std::vector<size_t>{1, 2, 4, 5}));
  EXPECT_EQ(second.manifest.runs[0].status, RunStatus::kComplete);
  EXPECT_EQ(second.manifest.runs[4].status, RunStatus::kInterrupted);
}

TEST(PlanBatch, ChangedSceneIsNotMistakenForAFinishedRun) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", kSweep);
  BatchPlan first = PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr);
  FinishRun(first, 0);
  // An unswept key changes: every point scene (and hash) changes.
  std::string changed = kSweep;
  changed.replace(changed.find("0.6, 0.3, 0.3"), 13, "0.8, 0.3, 0.3");
  WriteText(tmp.path() / "sweep.toml", changed);
  const BatchPlan second =
      PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr);
  EXPECT_EQ(second.pending.size(), 6u);
  EXPECT_NE(second.manifest.runs[0].scene_hash, first.manifest.runs[0].scene_hash);
  ASSERT_EQ(second.stale_dirs.size(), 1u);
  EXPECT_EQ(second.stale_dirs[0].filename(), first.manifest.runs[0].dir);
}

TEST(RunBatchLocal, FailingRunsAreRecordedAndTheBatchGoesOn) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", kSweep);
  BatchPlan plan = PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr);
  RunnerConfig config;
  config.command = {"/bin/sh", "-c", "echo 'cannot solve' >&2; exit 3", "sh"};
  RunPool pool(config, 2);
  std::FILE* sink = std::fopen("/dev/null", "w");
  Progress progress(plan.pending.size(), 0, false, sink);
  const BatchOutcome outcome = RunBatchLocal(plan, pool, progress, 0.0);
  std::fclose(sink);
  EXPECT_EQ(outcome.complete, 0u);
  EXPECT_EQ(outcome.not_complete, 6u);
  EXPECT_EQ(ExitCode(outcome), 1);
  const Manifest on_disk = ReadManifest(tmp.path() / "out");
  ASSERT_EQ(on_disk.runs.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(on_disk.runs[i].index, i);
    EXPECT_EQ(on_disk.runs[i].status, RunStatus::kFailed);
    EXPECT_EQ(on_disk.runs[i].exit_code, 3);
    EXPECT_EQ(on_disk.runs[i].error, "cannot solve");
  }
  const std::string csv = ReadText(tmp.path() / "out" / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  EXPECT_THAT(csv, HasSubstr("\n5,0.03,1,"));
}

TEST(MergeResults, ShardsMergeToTheSingleFolderTable) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", kSweep);
  const auto sweep = tmp.path() / "sweep.toml";
  BatchPlan whole = PlanBatch(sweep, tmp.path() / "whole", Shard{}, nullptr);
  for (size_t p = 0; p < whole.manifest.runs.size(); ++p) FinishRun(whole, p);
  WriteBatchOutputs(whole);
  for (int k = 0; k < 2; ++k) {
    BatchPlan shard =
        PlanBatch(sweep, tmp.path() / ("shard" + std::to_string(k)), Shard{k, 2}, nullptr);
    for (size_t p = 0; p < shard.manifest.runs.size(); ++p) FinishRun(shard, p);
    WriteBatchOutputs(shard);
  }
  MergeResults({tmp.path() / "shard1", tmp.path() / "shard0"}, tmp.path() / "merged");
  const std::string expected = ReadText(tmp.path() / "whole" / "results.csv");
  EXPECT_THAT(expected, HasSubstr("D1.period"));
  EXPECT_EQ(ReadText(tmp.path() / "merged" / "results.csv"), expected);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "merged" / "runs" / whole.manifest.runs[3].dir /
                                      "summary.json"));
}

TEST(MergeResults, MissingShardIsReportedWithTheMissingRuns) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", kSweep);
  BatchPlan shard = PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "s0", Shard{0, 2}, nullptr);
  WriteBatchOutputs(shard);
  try {
    MergeResults({tmp.path() / "s0"}, tmp.path() / "merged");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("3 of the sweep's 6 runs are in none of the folders (runs 1, 3, 5)"));
  }
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "merged"));
}

TEST(MergeResults, FoldersOfDifferentSweepsAreRejected) {
  TempDir tmp;
  WriteText(tmp.path() / "a.toml", kSweep);
  std::string other = kSweep;
  other.replace(other.find("0.03]"), 4, "0.04");
  WriteText(tmp.path() / "b.toml", other);
  WriteBatchOutputs(PlanBatch(tmp.path() / "a.toml", tmp.path() / "a", Shard{0, 2}, nullptr));
  WriteBatchOutputs(PlanBatch(tmp.path() / "b.toml", tmp.path() / "b", Shard{1, 2}, nullptr));
  try {
    MergeResults({tmp.path() / "a", tmp.path() / "b"}, tmp.path() / "merged");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("hold different sweeps"));
  }
}

}  // namespace
}  // namespace shoal::batch
