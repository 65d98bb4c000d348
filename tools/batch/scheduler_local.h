#pragma once
/// Runs a batch plan on this machine: up to `jobs` runs at once, in index order, recording each
/// outcome as it arrives, until every run has ended or a signal asks the batch to stop.

#include "tools/batch/batch_plan.h"
#include "tools/batch/progress.h"
#include "tools/batch/run_pool.h"

namespace shoal::batch {

/// How a batch ended.
struct BatchOutcome {
  size_t complete = 0;       ///< runs of the plan now complete (including earlier sessions)
  size_t not_complete = 0;   ///< failed, incomplete, interrupted or never started
  int interrupt_signal = 0;  ///< the signal that stopped the batch, 0 if none
};

/// Exit code of `shoal batch` for an outcome: 0 all complete, 1 some runs not complete,
/// 128 + signal when interrupted.
int ExitCode(const BatchOutcome& outcome);

/// Counts complete and not complete runs of `plan`.
BatchOutcome CountOutcome(const BatchPlan& plan, int interrupt_signal);

/// Executes plan.pending with `pool` (removing plan.stale_dirs first), updating plan.manifest,
/// rewriting manifest.json at most once per `manifest_interval` seconds and at the end, when
/// results.csv is written too. Stops early (interrupting the running runs) when
/// PendingInterrupt() becomes non-zero.
BatchOutcome RunBatchLocal(BatchPlan& plan,
                           RunPool& pool,
                           Progress& progress,
                           double manifest_interval = 1.0);

}  // namespace shoal::batch
