#include "tools/batch/scheduler_local.h"

#include <chrono>
#include <thread>

#include "tools/batch/interrupt.h"

namespace shoal::batch {

int ExitCode(const BatchOutcome& outcome) {
  if (outcome.interrupt_signal) return InterruptExitCode(outcome.interrupt_signal);
  return outcome.not_complete ? 1 : 0;
}

BatchOutcome CountOutcome(const BatchPlan& plan, int interrupt_signal) {
  BatchOutcome outcome;
  outcome.interrupt_signal = interrupt_signal;
  for (const RunRecord& r : plan.manifest.runs) {
    (r.status == RunStatus::kComplete ? outcome.complete : outcome.not_complete)++;
  }
  return outcome;
}

BatchOutcome RunBatchLocal(BatchPlan& plan,
                           RunPool& pool,
                           Progress& progress,
                           double manifest_interval) {
  for (const auto& dir : plan.stale_dirs) std::filesystem::remove_all(dir);
  WriteBatchOutputs(plan);  // the folder says what is pending before anything runs

  auto last_write = std::chrono::steady_clock::now();
  bool dirty = false;
  auto record = [&](const RunRecord& r) {
    plan.manifest.runs[plan.Position(r.index)] = r;
    progress.RunFinished(r);
    dirty = true;
  };

  size_t next = 0;
  int signal = 0;
  while (next < plan.pending.size() || pool.running() > 0) {
    if ((signal = PendingInterrupt()) != 0) break;
    while (next < plan.pending.size() && pool.free_slots() > 0) {
      RunJob job = plan.Job(plan.pending[next++]);
      plan.manifest.runs[plan.Position(job.record.index)].status = RunStatus::kRunning;
      pool.Start(std::move(job));
      dirty = true;
    }
    for (const RunRecord& r : pool.Poll()) record(r);
    const auto now = std::chrono::steady_clock::now();
    if (dirty && std::chrono::duration<double>(now - last_write).count() >= manifest_interval) {
      WriteManifest(plan.results_dir, plan.manifest);
      last_write = now;
      dirty = false;
    }
    progress.Tick(pool.running());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (signal) {
    for (const RunRecord& r : pool.InterruptAll()) record(r);
  }
  WriteBatchOutputs(plan);
  return CountOutcome(plan, signal);
}

}  // namespace shoal::batch
