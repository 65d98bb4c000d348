// Its own test program: the interrupt flag is process-wide and, once raised, stays raised.
#include "tools/batch/interrupt.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "tests/batch/test_util.h"
#include "tools/batch/batch_plan.h"
#include "tools/batch/scheduler_local.h"

namespace shoal::batch {
namespace {

using testing::TempDir;
using testing::WriteText;

TEST(RunBatchLocal, SigtermStopsRunsAndLeavesTheRestPending) {
  TempDir tmp;
  WriteText(tmp.path() / "sweep.toml", R"(
[simulation]
seed = 1
duration = 1.0
[[sweep.parameter]]
path = "simulation.duration"
values = [1.0, 2.0, 3.0]
)");
  BatchPlan plan = PlanBatch(tmp.path() / "sweep.toml", tmp.path() / "out", Shard{}, nullptr);
  RunnerConfig config;
  // A run that never ends by itself (process handling only, no results).
  config.command = {"/bin/sh", "-c", "touch started; while :; do sleep 0.05; done", "sh"};
  config.kill_grace = 0.5;
  RunPool pool(config, 1);
  InstallInterruptHandlers();
  ASSERT_EQ(PendingInterrupt(), 0);
  std::thread killer([&] {
    const auto started = plan.results_dir / "runs" / plan.manifest.runs[0].dir / "started";
    for (int i = 0; i < 1000 && !std::filesystem::exists(started); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(::getpid(), SIGTERM);
  });
  std::FILE* sink = std::fopen("/dev/null", "w");
  Progress progress(plan.pending.size(), 0, false, sink);
  const auto t0 = std::chrono::steady_clock::now();
  const BatchOutcome outcome = RunBatchLocal(plan, pool, progress, 0.0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  killer.join();
  std::fclose(sink);
  EXPECT_EQ(outcome.interrupt_signal, SIGTERM);
  EXPECT_EQ(ExitCode(outcome), 128 + SIGTERM);
  EXPECT_LT(seconds, 12.0);  // stopped, not run to completion (it never completes)
  const Manifest on_disk = ReadManifest(tmp.path() / "out");
  ASSERT_EQ(on_disk.runs.size(), 3u);
  EXPECT_EQ(on_disk.runs[0].status, RunStatus::kInterrupted);
  EXPECT_EQ(on_disk.runs[1].status, RunStatus::kPending);
  EXPECT_EQ(on_disk.runs[2].status, RunStatus::kPending);
  EXPECT_EQ(ReadRunRecord(tmp.path() / "out" / "runs" / on_disk.runs[0].dir)->status,
            RunStatus::kInterrupted);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out" / "results.csv"));
}

}  // namespace
}  // namespace shoal::batch
