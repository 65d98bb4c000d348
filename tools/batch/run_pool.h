#pragma once
/// Up to N runs at once, each a `shoal run scene.toml -o .` child process working in its run
/// folder (so messages name "scene.toml", the same in every result folder). The pool
/// prepares each run folder (fresh, with scene.toml and a run.json saying "running"), starts
/// the child, and when it ends classifies the outcome and writes the final run.json. Used by
/// the local scheduler and by every MPI rank.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/batch/child_process.h"
#include "tools/batch/run_record.h"

namespace shoal::batch {

/// How runs are executed.
struct RunnerConfig {
  /// Command prefix (argv[0] an absolute path); the pool appends "scene.toml -o ." and starts
  /// it in the run folder. Normally {<the shoal executable>, "run"}.
  std::vector<std::string> command;
  /// OMP_NUM_THREADS given to each run unless the environment already sets it.
  int threads_per_run = 1;
  /// [s] between SIGTERM and SIGKILL when stopping a run.
  double kill_grace = 2.0;
  /// Bytes of stderr kept in the record of a failed run.
  size_t stderr_tail_bytes = 2000;
};

/// One run to execute: its folder (created fresh) and its identity.
struct RunJob {
  std::filesystem::path dir;  ///< RESULTS/runs/<dir name>
  std::string scene_text;     ///< written as dir/scene.toml
  RunRecord record;           ///< index, dir, hash, values, seed filled in
};

/// Outcome of a run from its exit status and its folder (summary.json status, stderr tail).
/// Exposed for tests.
RunRecord ClassifyRun(RunRecord record,
                      const ChildExit& exit,
                      const std::filesystem::path& dir,
                      size_t stderr_tail_bytes);

/// The last `max_bytes` of `path`, starting at a line boundary when it was cut; "" if missing.
std::string FileTail(const std::filesystem::path& path, size_t max_bytes);

/// A pool of up to `slots` concurrent runs.
class RunPool {
 public:
  RunPool(RunnerConfig config, int slots);
  ~RunPool();
  RunPool(const RunPool&) = delete;
  RunPool& operator=(const RunPool&) = delete;

  /// Number of runs that could start now.
  int free_slots() const { return slots_ - static_cast<int>(running_.size()); }
  /// Number of runs in progress.
  size_t running() const { return running_.size(); }
  /// Indices of the runs in progress.
  std::vector<size_t> running_indices() const;

  /// Prepares `job.dir` and starts the run. Requires free_slots() > 0. A run that cannot even
  /// start (e.g. the folder cannot be written) is returned by the next Poll() as failed.
  void Start(RunJob job);
  /// Runs that ended since the last call, with their final records (run.json written).
  std::vector<RunRecord> Poll();
  /// Stops every run (SIGTERM, then SIGKILL after the grace time), marks them interrupted
  /// (run.json written) and returns their records.
  std::vector<RunRecord> InterruptAll();

 private:
  struct Active {
    RunJob job;
    ChildProcess child;
    std::chrono::steady_clock::time_point started;
  };
  RunnerConfig config_;
  int slots_;
  std::vector<Active> running_;
  std::vector<RunRecord> not_started_;  // runs whose start failed, reported by Poll()
};

}  // namespace shoal::batch
