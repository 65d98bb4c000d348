#pragma once
/// Runs a batch across the ranks of an MPI job (`mpirun -np N shoal batch ...`): rank 0 plans
/// the batch and hands out run indices on demand (dynamic scheduling; it also runs `jobs` runs
/// itself), every other rank asks for work whenever one of its `jobs` slots is free, runs it as
/// a child process in the shared result folder and sends the outcome back. Rank 0 alone writes
/// manifest.json and results.csv. A rank that dies loses only the runs it was executing: their
/// folders say "running", and the next batch over the same folder runs them again.
///
/// The result folder must be on a file system all ranks see (as on any cluster).

#include <functional>

#include "tools/batch/batch_plan.h"
#include "tools/batch/run_pool.h"
#include "tools/batch/scheduler_local.h"

namespace shoal::batch {

/// True when this process was started by an MPI launcher (OMPI_COMM_WORLD_SIZE or PMIX_RANK in
/// the environment); only then is MPI initialised.
bool LaunchedByMpi();

/// MPI_Init on construction, MPI_Finalize on destruction (unless Abandon() was called).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks on this node (OMPI_COMM_WORLD_LOCAL_SIZE, else 1): to divide the cores.
  int local_size() const;
  /// Skip MPI_Finalize (after an interrupt another rank may never reach it).
  void Abandon() { abandoned_ = true; }

 private:
  int rank_ = 0, size_ = 1;
  bool abandoned_ = false;
};

/// The MPI batch. `plan_batch` runs on rank 0 only (it may throw InputError, which every rank
/// then reports as exit code 2 after rank 0 rethrows it). `make_progress` builds rank 0's
/// reporter for (runs to do, runs skipped). Returns the outcome on rank 0; other ranks return
/// their own (interrupt_signal set if they were stopped).
BatchOutcome RunBatchMpi(
    MpiSession& session,
    const std::function<BatchPlan()>& plan_batch,
    RunPool& pool,
    const std::function<std::unique_ptr<Progress>(size_t, size_t)>& make_progress,
    double manifest_interval = 1.0);

}  // namespace shoal::batch
