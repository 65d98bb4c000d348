#include "tools/batch/run_pool.h"

#include <fmt/format.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"

namespace shoal::batch {
namespace {

constexpr const char* kSummaryFile = "summary.json";

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string FileTail(const std::filesystem::path& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.size() > max_bytes) {
    text = text.substr(text.size() - max_bytes);
    const size_t newline = text.find('\n');
    if (newline != std::string::npos && newline + 1 < text.size()) text = text.substr(newline + 1);
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

RunRecord ClassifyRun(RunRecord record,
                      const ChildExit& exit,
                      const std::filesystem::path& dir,
                      size_t stderr_tail_bytes) {
  record.exit_code = exit.exit_code;
  record.signal = exit.signal;
  const std::string tail = FileTail(dir / "stderr.txt", stderr_tail_bytes);
  if (exit.signal != 0) {
    record.status = RunStatus::kFailed;
    record.error = fmt::format("shoal run killed by {}{}{}", SignalName(exit.signal),
                               tail.empty() ? "" : "\n", tail);
    return record;
  }
  if (exit.exit_code != 0) {
    record.status = RunStatus::kFailed;
    record.error =
        tail.empty() ? fmt::format("shoal run exited with code {}", exit.exit_code) : tail;
    return record;
  }
  std::ifstream in(dir / kSummaryFile, std::ios::binary);
  if (!in) {
    record.status = RunStatus::kFailed;
    record.error = "shoal run exited 0 but wrote no summary.json";
    return record;
  }
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    record.status = RunStatus::kFailed;
    record.error = fmt::format("summary.json is not valid JSON: {}", e.what());
    return record;
  }
  const std::string status =
      summary.is_object() && summary.contains("status") && summary["status"].is_string()
          ? summary["status"].get<std::string>()
          : "";
  if (status == "complete") {
    record.status = RunStatus::kComplete;
    record.error.clear();
  } else {
    record.status = RunStatus::kIncomplete;
    record.error = status.empty() ? "summary.json has no status"
                                  : fmt::format("summary.json status is '{}'", status);
    if (!tail.empty()) record.error += "\n" + tail;
  }
  return record;
}

RunPool::RunPool(RunnerConfig config, int slots) : config_(std::move(config)), slots_(slots) {
  SHOAL_CHECK(slots_ >= 1) << slots_;
  SHOAL_CHECK(!config_.command.empty()) << "no run command";
}

RunPool::~RunPool() {
  // Never leave children behind, whatever path leads here (exceptions included).
  for (Active& a : running_) a.child.Terminate(config_.kill_grace);
}

std::vector<size_t> RunPool::running_indices() const {
  std::vector<size_t> indices;
  for (const Active& a : running_) indices.push_back(a.job.record.index);
  return indices;
}

void RunPool::Start(RunJob job) {
  SHOAL_CHECK(free_slots() > 0) << "no free slot";
  RunRecord& record = job.record;
  try {
    // A fresh folder: nothing from an earlier attempt can be mistaken for this run's output.
    std::filesystem::remove_all(job.dir);
    std::filesystem::create_directories(job.dir);
    WriteFileAtomic(job.dir / "scene.toml", job.scene_text);
    record.status = RunStatus::kRunning;
    record.exit_code = 0;
    record.signal = 0;
    record.error.clear();
    record.wall_time = 0.0;
    WriteRunRecord(job.dir, record);
    std::vector<std::string> argv = config_.command;
    argv.push_back("scene.toml");
    argv.push_back("-o");
    argv.push_back(".");
    std::vector<std::string> env;
    if (!std::getenv("OMP_NUM_THREADS")) {
      env.push_back(fmt::format("OMP_NUM_THREADS={}", config_.threads_per_run));
    }
    ChildProcess child =
        ChildProcess::Start(argv, job.dir, job.dir / "stdout.txt", job.dir / "stderr.txt", env);
    running_.push_back(Active{std::move(job), std::move(child), std::chrono::steady_clock::now()});
  } catch (const std::exception& e) {
    record.status = RunStatus::kFailed;
    record.exit_code = -1;
    record.error = fmt::format("could not start the run: {}", e.what());
    not_started_.push_back(record);
  }
}

std::vector<RunRecord> RunPool::Poll() {
  std::vector<RunRecord> finished = std::move(not_started_);
  not_started_.clear();
  for (size_t i = 0; i < running_.size();) {
    Active& a = running_[i];
    if (const auto exit = a.child.Poll()) {
      RunRecord record = ClassifyRun(a.job.record, *exit, a.job.dir, config_.stderr_tail_bytes);
      record.wall_time = SecondsSince(a.started);
      WriteRunRecord(a.job.dir, record);
      finished.push_back(std::move(record));
      running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  return finished;
}

std::vector<RunRecord> RunPool::InterruptAll() {
  for (const Active& a : running_) a.child.Signal(SIGTERM);  // all at once, then wait
  std::vector<RunRecord> stopped;
  for (Active& a : running_) {
    const ChildExit exit = a.child.Terminate(config_.kill_grace);
    RunRecord record = a.job.record;
    record.status = RunStatus::kInterrupted;
    record.exit_code = exit.exit_code;
    record.signal = exit.signal;
    record.error = "interrupted by the batch; run it again to finish";
    record.wall_time = SecondsSince(a.started);
    WriteRunRecord(a.job.dir, record);
    stopped.push_back(std::move(record));
  }
  running_.clear();
  return stopped;
}

}  // namespace shoal::batch
