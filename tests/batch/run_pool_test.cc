#include "tools/batch/run_pool.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <thread>

#include "tests/batch/test_util.h"

namespace shoal::batch {
namespace {

using ::testing::HasSubstr;
using testing::ReadText;
using testing::TempDir;
using testing::WriteText;

// These tests drive the pool with /bin/sh scripts in place of `shoal run`: they exercise
// process handling (exit codes, signals, stderr, folders, environment), never results.
RunnerConfig ShellConfig(const std::string& script) {
  RunnerConfig config;
  config.command = {"/bin/sh", "-c", script, "sh"};  // the pool appends scene.toml -o .
  config.kill_grace = 0.5;
  return config;
}

RunJob Job(const TempDir& tmp, size_t index) {
  RunJob job;
  job.record.index = index;
  job.record.dir = "run" + std::to_string(index);
  job.record.scene_hash = "0123456789abcdef";
  job.dir = tmp.path() / job.record.dir;
  job.scene_text = "# scene " + std::to_string(index) + "\n";
  return job;
}

std::vector<RunRecord> WaitAll(RunPool& pool, double timeout_s = 20.0) {
  std::vector<RunRecord> done;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (pool.running() > 0 && std::chrono::steady_clock::now() < deadline) {
    for (auto& r : pool.Poll()) done.push_back(r);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (auto& r : pool.Poll()) done.push_back(r);
  return done;
}

bool ProcessAlive(pid_t pid) { return ::kill(pid, 0) == 0; }

TEST(RunPool, FailingRunKeepsExitCodeAndStderrTail) {
  TempDir tmp;
  RunPool pool(ShellConfig("echo first line >&2; echo 'the real error' >&2; exit 3"), 1);
  pool.Start(Job(tmp, 0));
  const auto done = WaitAll(pool);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].status, RunStatus::kFailed);
  EXPECT_EQ(done[0].exit_code, 3);
  EXPECT_THAT(done[0].error, HasSubstr("the real error"));
  const auto on_disk = ReadRunRecord(tmp.path() / "run0");
  ASSERT_TRUE(on_disk.has_value());
  EXPECT_EQ(on_disk->status, RunStatus::kFailed);
  EXPECT_EQ(on_disk->exit_code, 3);
}

TEST(RunPool, RunWorksInItsFolderWithItsScene) {
  TempDir tmp;
  // Exit 0 only if cwd holds the scene and the arguments are "scene.toml -o .".
  RunPool pool(ShellConfig("test -f \"$1\" && test \"$2\" = -o && test \"$3\" = . && "
                           "grep -q 'scene 4' scene.toml || exit 9"),
               1);
  pool.Start(Job(tmp, 4));
  const auto done = WaitAll(pool);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].exit_code, 0);
  // Exit 0 without summary.json is not a finished run.
  EXPECT_EQ(done[0].status, RunStatus::kFailed);
  EXPECT_THAT(done[0].error, HasSubstr("no summary.json"));
}

TEST(RunPool, RunKilledBySignalIsRecordedWithTheSignalName) {
  TempDir tmp;
  RunPool pool(ShellConfig("kill -SEGV $$"), 1);
  pool.Start(Job(tmp, 0));
  const auto done = WaitAll(pool);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].status, RunStatus::kFailed);
  EXPECT_EQ(done[0].signal, SIGSEGV);
  EXPECT_EQ(done[0].exit_code, -1);
  EXPECT_THAT(done[0].error, HasSubstr("SIGSEGV"));
}

TEST(RunPool, MpiLauncherVariablesDoNotReachRuns) {
  TempDir tmp;
  ::setenv("OMPI_COMM_WORLD_SIZE", "4", 1);
  ::setenv("PMIX_RANK", "1", 1);
  RunPool pool(ShellConfig("test -z \"$OMPI_COMM_WORLD_SIZE$PMIX_RANK\" || exit 5"), 1);
  pool.Start(Job(tmp, 0));
  const auto done = WaitAll(pool);
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("PMIX_RANK");
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].exit_code, 0);
}

TEST(RunPool, StartingARunClearsTheFolderOfAnEarlierAttempt) {
  TempDir tmp;
  WriteText(tmp.path() / "run0" / "summary.json", "{\"status\": \"complete\"}");
  RunPool pool(ShellConfig("exit 0"), 1);
  pool.Start(Job(tmp, 0));
  const auto done = WaitAll(pool);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].status, RunStatus::kFailed);  // the old summary.json is gone
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "run0" / "summary.json"));
}

TEST(RunPool, RunsUpToSlotsAtOnce) {
  TempDir tmp;
  // Each run records its start, waits until two runs have started (or 10 s), and exits 0.
  const std::string marker = (tmp.path() / "started").string();
  RunPool pool(ShellConfig("echo x >> '" + marker + "'; i=0; while [ $(wc -l < '" + marker +
                           "') -lt 2 ] && [ $i -lt 1000 ]; do sleep 0.01; i=$((i+1)); done; "
                           "[ $i -lt 1000 ] || exit 8"),
               2);
  pool.Start(Job(tmp, 0));
  EXPECT_EQ(pool.free_slots(), 1);
  pool.Start(Job(tmp, 1));
  EXPECT_EQ(pool.free_slots(), 0);
  const auto done = WaitAll(pool);
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0].exit_code, 0);
  EXPECT_EQ(done[1].exit_code, 0);
}

TEST(RunPool, InterruptKillsRunsAndMarksThemInterrupted) {
  TempDir tmp;
  // The script ignores SIGTERM, so the pool must escalate to SIGKILL.
  RunPool pool(ShellConfig("trap '' TERM; echo $$ > pid; while :; do sleep 0.05; done"), 2);
  pool.Start(Job(tmp, 0));
  pool.Start(Job(tmp, 1));
  const auto pid_file = tmp.path() / "run1" / "pid";
  for (int i = 0; i < 500 && ReadText(pid_file).empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const pid_t pid = std::stoi(ReadText(pid_file));
  ASSERT_TRUE(ProcessAlive(pid));
  const auto stopped = pool.InterruptAll();
  ASSERT_EQ(stopped.size(), 2u);
  EXPECT_EQ(pool.running(), 0u);
  EXPECT_FALSE(ProcessAlive(pid));
  for (const auto& r : stopped) {
    EXPECT_EQ(r.status, RunStatus::kInterrupted);
    EXPECT_EQ(ReadRunRecord(tmp.path() / r.dir)->status, RunStatus::kInterrupted);
  }
}

TEST(ClassifyRun, SummaryStatusDecidesCompleteOrIncomplete) {
  TempDir tmp;
  WriteText(tmp.path() / "a" / "summary.json", R"({"status": "complete", "devices": {}})");
  WriteText(tmp.path() / "b" / "summary.json", R"({"status": "incomplete"})");
  WriteText(tmp.path() / "c" / "summary.json", R"({"status": )");
  EXPECT_EQ(ClassifyRun({}, ChildExit{0, 0}, tmp.path() / "a", 100).status, RunStatus::kComplete);
  const RunRecord b = ClassifyRun({}, ChildExit{0, 0}, tmp.path() / "b", 100);
  EXPECT_EQ(b.status, RunStatus::kIncomplete);
  EXPECT_THAT(b.error, HasSubstr("'incomplete'"));
  EXPECT_EQ(ClassifyRun({}, ChildExit{0, 0}, tmp.path() / "c", 100).status, RunStatus::kFailed);
  // A non-zero exit fails the run even when a summary exists.
  EXPECT_EQ(ClassifyRun({}, ChildExit{2, 0}, tmp.path() / "a", 100).status, RunStatus::kFailed);
}

TEST(FileTail, KeepsTheLastWholeLines) {
  TempDir tmp;
  WriteText(tmp.path() / "log", "line one\nline two\nline three\n");
  EXPECT_EQ(FileTail(tmp.path() / "log", 15), "line three");
  EXPECT_EQ(FileTail(tmp.path() / "log", 1000), "line one\nline two\nline three");
  EXPECT_EQ(FileTail(tmp.path() / "missing", 10), "");
}

}  // namespace
}  // namespace shoal::batch
