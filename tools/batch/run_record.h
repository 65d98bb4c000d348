#pragma once
/// What the batch knows about one run: identity (index, folder, scene hash, swept values,
/// seed) and outcome (status, exit code, error). Each run folder holds its own record as
/// run.json, written atomically by the process that ran it; it is the ground truth when a batch
/// resumes, and manifest.json collects all of them.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace shoal::batch {

/// Outcome of one run.
enum class RunStatus {
  kPending,      ///< not started
  kRunning,      ///< started; seen on disk after a crash or kill, it means "unfinished"
  kComplete,     ///< `shoal run` exited 0 and its summary.json says "complete"
  kIncomplete,   ///< `shoal run` exited 0 but its summary.json does not say "complete"
  kFailed,       ///< non-zero exit, killed by a signal, or no summary.json
  kInterrupted,  ///< stopped by the batch (Ctrl-C, SIGTERM)
};

/// "pending", "running", "complete", "incomplete", "failed", "interrupted".
const char* ToString(RunStatus status);
/// Inverse of ToString; nullopt for unknown text.
std::optional<RunStatus> ParseRunStatus(const std::string& text);

/// Identity and outcome of one run.
struct RunRecord {
  size_t index = 0;                 ///< run index in the sweep
  std::string dir;                  ///< folder name under RESULTS/runs/
  std::string scene_hash;           ///< HexDigest(Fnv1a64(scene.toml bytes))
  std::vector<std::string> values;  ///< swept values, FormatSweepValue text, parameter order
  int replicate = 0;
  std::optional<int64_t> seed;  ///< the run's seed, when the scene has a seed key
  RunStatus status = RunStatus::kPending;
  int exit_code = 0;       ///< of `shoal run`; -1 when it died from a signal
  int signal = 0;          ///< the signal that ended it, 0 if none
  std::string error;       ///< tail of stderr (failed runs) or why it is not complete
  double wall_time = 0.0;  ///< [s] time the run took (not part of results.csv)
};

/// JSON form (run.json, manifest entries).
nlohmann::ordered_json ToJson(const RunRecord& record);
/// Parses the JSON form; throws InputError naming `where` when a field is missing or wrong.
RunRecord RunRecordFromJson(const nlohmann::ordered_json& json, const std::string& where);

/// Reads `dir`/run.json; nullopt when it does not exist or cannot be parsed (a folder whose
/// record is unreadable is treated as never run).
std::optional<RunRecord> ReadRunRecord(const std::filesystem::path& dir);
/// Writes `dir`/run.json atomically.
void WriteRunRecord(const std::filesystem::path& dir, const RunRecord& record);

/// Folder name of a run: zero-padded index (width max(4, digits of num_points - 1)), '-', the
/// first 8 hex digits of the scene hash: "0042-3fa2c1d9".
std::string RunDirName(size_t index, size_t num_points, const std::string& scene_hash);

}  // namespace shoal::batch
