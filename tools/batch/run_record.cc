#include "tools/batch/run_record.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"

namespace shoal::batch {
namespace {

constexpr const char* kRunRecordFile = "run.json";

template <typename T>
T Field(const nlohmann::ordered_json& json, const char* key, const std::string& where) {
  if (!json.contains(key)) throw InputError(fmt::format("{}: missing field '{}'", where, key));
  try {
    return json.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: field '{}': {}", where, key, e.what()));
  }
}

}  // namespace

const char* ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kPending:
      return "pending";
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kComplete:
      return "complete";
    case RunStatus::kIncomplete:
      return "incomplete";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

std::optional<RunStatus> ParseRunStatus(const std::string& text) {
  for (RunStatus s : {RunStatus::kPending, RunStatus::kRunning, RunStatus::kComplete,
                      RunStatus::kIncomplete, RunStatus::kFailed, RunStatus::kInterrupted}) {
    if (text == ToString(s)) return s;
  }
  return std::nullopt;
}

nlohmann::ordered_json ToJson(const RunRecord& r) {
  nlohmann::ordered_json json;
  json["index"] = r.index;
  json["dir"] = r.dir;
  json["scene_hash"] = r.scene_hash;
  json["values"] = r.values;
  json["replicate"] = r.replicate;
  json["seed"] = r.seed ? nlohmann::ordered_json(*r.seed) : nlohmann::ordered_json(nullptr);
  json["status"] = ToString(r.status);
  json["exit_code"] = r.exit_code;
  json["signal"] = r.signal;
  json["error"] = r.error;
  json["wall_time"] = r.wall_time;
  return json;
}

RunRecord RunRecordFromJson(const nlohmann::ordered_json& json, const std::string& where) {
  if (!json.is_object()) throw InputError(where + ": a run record must be a JSON object");
  RunRecord r;
  r.index = Field<size_t>(json, "index", where);
  r.dir = Field<std::string>(json, "dir", where);
  r.scene_hash = Field<std::string>(json, "scene_hash", where);
  r.values = Field<std::vector<std::string>>(json, "values", where);
  r.replicate = Field<int>(json, "replicate", where);
  if (json.contains("seed") && !json.at("seed").is_null())
    r.seed = Field<int64_t>(json, "seed", where);
  const std::string status = Field<std::string>(json, "status", where);
  const auto parsed = ParseRunStatus(status);
  if (!parsed) throw InputError(fmt::format("{}: unknown run status '{}'", where, status));
  r.status = *parsed;
  r.exit_code = Field<int>(json, "exit_code", where);
  r.signal = Field<int>(json, "signal", where);
  r.error = Field<std::string>(json, "error", where);
  r.wall_time = Field<double>(json, "wall_time", where);
  return r;
}

std::optional<RunRecord> ReadRunRecord(const std::filesystem::path& dir) {
  std::ifstream in(dir / kRunRecordFile, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  try {
    return RunRecordFromJson(nlohmann::ordered_json::parse(text.str()),
                             (dir / kRunRecordFile).string());
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void WriteRunRecord(const std::filesystem::path& dir, const RunRecord& record) {
  WriteFileAtomic(dir / kRunRecordFile, ToJson(record).dump(2) + "\n");
}

std::string RunDirName(size_t index, size_t num_points, const std::string& scene_hash) {
  size_t width = 1;
  for (size_t n = num_points > 0 ? num_points - 1 : 0; n >= 10; n /= 10) ++width;
  width = std::max<size_t>(width, 4);
  return fmt::format("{:0{}}-{}", index, width, scene_hash.substr(0, 8));
}

}  // namespace shoal::batch
