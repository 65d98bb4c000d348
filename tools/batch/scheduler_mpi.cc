#include "tools/batch/scheduler_mpi.h"

// The C API only: the deprecated C++ bindings do not compile cleanly with -Wextra.
#define OMPI_SKIP_MPICXX 1
#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "common/error.h"
#include "tools/batch/interrupt.h"
#include "tools/batch/shard.h"

namespace shoal::batch {
namespace {

enum Tag : int {
  kTagRequest = 1,  // worker -> master: a free slot; payload: the worker's slot count (int)
  kTagResult = 2,   // worker -> master: a finished run; payload: RunRecord JSON
  kTagAssign = 3,   // master -> worker: a run; payload: {"dir", "scene", "record"} JSON
  kTagNoWork = 4,   // master -> worker: nothing left for that slot
};

void SendText(const std::string& text, int dest, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

// Receives the message announced by `status` (after MPI_Iprobe).
std::string ReceiveText(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

std::string EncodeJob(const RunJob& job) {
  nlohmann::ordered_json json;
  json["dir"] = job.dir.string();
  json["scene"] = job.scene_text;
  json["record"] = ToJson(job.record);
  return json.dump();
}

RunJob DecodeJob(const std::string& text) {
  const auto json = nlohmann::ordered_json::parse(text);
  return RunJob{json.at("dir").get<std::string>(), json.at("scene").get<std::string>(),
                RunRecordFromJson(json.at("record"), "MPI run assignment")};
}

// Rank 0: plans, hands out runs, runs its own share, collects results.
BatchOutcome Master(MpiSession& session,
                    BatchPlan& plan,
                    RunPool& pool,
                    Progress& progress,
                    double manifest_interval) {
  for (const auto& dir : plan.stale_dirs) std::filesystem::remove_all(dir);
  WriteBatchOutputs(plan);
  const int workers = session.size() - 1;
  std::vector<int> slots(session.size(), -1);  // -1: not heard from yet
  std::vector<long> requests(session.size(), 0), results(session.size(), 0);
  std::map<size_t, int> outstanding;  // run index -> worker executing it
  auto last_write = std::chrono::steady_clock::now();
  bool dirty = false;
  auto record = [&](const RunRecord& r) {
    plan.manifest.runs[plan.Position(r.index)] = r;
    progress.RunFinished(r);
    dirty = true;
  };
  auto all_answered = [&] {
    for (int w = 1; w <= workers; ++w) {
      if (slots[w] < 0 || requests[w] != slots[w] + results[w]) return false;
    }
    return true;
  };

  size_t next = 0;
  int signal = 0;
  while (next < plan.pending.size() || pool.running() > 0 || !outstanding.empty() || !all_answered()) {
    if ((signal = PendingInterrupt()) != 0) break;
    bool idle = true;
    while (next < plan.pending.size() && pool.free_slots() > 0) {
      RunJob job = plan.Job(plan.pending[next++]);
      plan.manifest.runs[plan.Position(job.record.index)].status = RunStatus::kRunning;
      pool.Start(std::move(job));
      idle = false;
    }
    for (const RunRecord& r : pool.Poll()) {
      record(r);
      idle = false;
    }
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    while (flag) {
      idle = false;
      const int w = status.MPI_SOURCE;
      const std::string text = ReceiveText(status);
      if (status.MPI_TAG == kTagRequest) {
        slots[w] = std::stoi(text);
        ++requests[w];
        if (next < plan.pending.size()) {
          RunJob job = plan.Job(plan.pending[next++]);
          plan.manifest.runs[plan.Position(job.record.index)].status = RunStatus::kRunning;
          outstanding[job.record.index] = w;
          SendText(EncodeJob(job), w, kTagAssign);
          dirty = true;
        } else {
          SendText("", w, kTagNoWork);
        }
      } else if (status.MPI_TAG == kTagResult) {
        const RunRecord r = RunRecordFromJson(nlohmann::ordered_json::parse(text),
                                              fmt::format("result from rank {}", w));
        outstanding.erase(r.index);
        ++results[w];
        record(r);
      }
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    }
    const auto now = std::chrono::steady_clock::now();
    if (dirty && std::chrono::duration<double>(now - last_write).count() >= manifest_interval) {
      WriteManifest(plan.results_dir, plan.manifest);
      last_write = now;
      dirty = false;
    }
    progress.Tick(pool.running() + outstanding.size());
    if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (signal) {
    for (const RunRecord& r : pool.InterruptAll()) record(r);
    // Runs out on other ranks: those ranks mark their folders; the manifest says interrupted.
    for (const auto& [index, w] : outstanding) {
      RunRecord& r = plan.manifest.runs[plan.Position(index)];
      r.status = RunStatus::kInterrupted;
      r.error = fmt::format("interrupted while running on MPI rank {}; run the batch again", w);
    }
  }
  WriteBatchOutputs(plan);
  return CountOutcome(plan, signal);
}

// Ranks > 0: ask for runs while slots are free, run them, report them.
BatchOutcome Worker(RunPool& pool) {
  const int slots = pool.free_slots();
  const std::string slot_text = std::to_string(slots);
  for (int s = 0; s < slots; ++s) SendText(slot_text, 0, kTagRequest);
  int retired = 0;  // slots told "no work"
  BatchOutcome outcome;
  while (retired < slots || pool.running() > 0) {
    if (const int signal = PendingInterrupt()) {
      pool.InterruptAll();
      outcome.interrupt_signal = signal;
      return outcome;
    }
    bool idle = true;
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    while (flag) {
      idle = false;
      const std::string text = ReceiveText(status);
      if (status.MPI_TAG == kTagAssign) {
        pool.Start(DecodeJob(text));
      } else if (status.MPI_TAG == kTagNoWork) {
        ++retired;
      }
      MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    }
    for (const RunRecord& r : pool.Poll()) {
      idle = false;
      SendText(ToJson(r).dump(), 0, kTagResult);
      (r.status == RunStatus::kComplete ? outcome.complete : outcome.not_complete)++;
      SendText(slot_text, 0, kTagRequest);
    }
    if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return outcome;
}

}  // namespace

bool LaunchedByMpi() {
  return GetEnv("OMPI_COMM_WORLD_SIZE").has_value() || GetEnv("PMIX_RANK").has_value();
}

MpiSession::MpiSession() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (!abandoned_) MPI_Finalize();
}

int MpiSession::local_size() const {
  const auto text = GetEnv("OMPI_COMM_WORLD_LOCAL_SIZE");
  if (!text) return 1;
  try {
    return std::max(1, std::stoi(*text));
  } catch (const std::exception&) {
    return 1;
  }
}

BatchOutcome RunBatchMpi(
    MpiSession& session,
    const std::function<BatchPlan()>& plan_batch,
    RunPool& pool,
    const std::function<std::unique_ptr<Progress>(size_t, size_t)>& make_progress,
    double manifest_interval) {
  // Rank 0 plans; the others learn whether that worked before they ask for work.
  int planned = 0;
  std::optional<BatchPlan> plan;
  std::exception_ptr failure;
  if (session.rank() == 0) {
    try {
      plan = plan_batch();
      planned = 1;
    } catch (...) {
      failure = std::current_exception();
    }
  }
  MPI_Bcast(&planned, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!planned) {
    if (failure) std::rethrow_exception(failure);
    BatchOutcome outcome;
    outcome.not_complete = 1;  // rank 0 reports the error; exit code follows from it
    return outcome;
  }
  if (session.rank() != 0) return Worker(pool);
  try {
    const size_t skipped = plan->manifest.runs.size() - plan->pending.size();
    std::unique_ptr<Progress> progress = make_progress(plan->pending.size(), skipped);
    return Master(session, *plan, pool, *progress, manifest_interval);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shoal batch: rank 0 failed: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 4);
  }
  return BatchOutcome{};
}

}  // namespace shoal::batch
