#include "tools/batch/merge.h"

#include <fmt/format.h>

#include <map>

#include "common/atomic_file.h"
#include "common/error.h"
#include "tools/batch/results_table.h"

namespace shoal::batch {
namespace {

bool SamePath(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec) &&
         std::filesystem::equivalent(a, b, ec);
}

}  // namespace

Manifest MergeResults(const std::vector<std::filesystem::path>& inputs,
                      const std::filesystem::path& out) {
  if (inputs.empty()) throw InputError(SourceLocation{"--merge", 0, 0}, "no result folders given");
  std::vector<Manifest> manifests;
  for (const auto& input : inputs) manifests.push_back(ReadManifest(input));
  const Manifest& first = manifests.front();
  for (size_t i = 1; i < manifests.size(); ++i) {
    const Manifest& m = manifests[i];
    if (m.sweep_id != first.sweep_id || m.num_points != first.num_points ||
        m.parameters != first.parameters) {
      throw InputError(
          SourceLocation{"--merge", 0, 0},
          fmt::format("{} and {} hold different sweeps (sweep id {} vs {}); merge only "
                      "shards of one sweep file",
                      inputs[0].string(), inputs[i].string(), first.sweep_id, m.sweep_id));
    }
  }

  // One record per index; a complete run beats any other.
  std::map<size_t, std::pair<RunRecord, size_t>> chosen;  // index -> (record, input)
  for (size_t i = 0; i < manifests.size(); ++i) {
    for (const RunRecord& r : manifests[i].runs) {
      if (r.index >= first.num_points) {
        throw InputError(
            SourceLocation{(inputs[i] / "manifest.json").string(), 0, 0},
            fmt::format("run index {} is outside the sweep's {} runs", r.index, first.num_points));
      }
      auto it = chosen.find(r.index);
      if (it == chosen.end() ||
          (it->second.first.status != RunStatus::kComplete && r.status == RunStatus::kComplete)) {
        chosen[r.index] = {r, i};
      }
    }
  }
  if (chosen.size() != first.num_points) {
    std::string missing;
    size_t count = 0;
    for (size_t index = 0; index < first.num_points; ++index) {
      if (chosen.count(index)) continue;
      if (count < 10) missing += fmt::format("{}{}", count ? ", " : "", index);
      ++count;
    }
    throw InputError(
        SourceLocation{"--merge", 0, 0},
        fmt::format("{} of the sweep's {} runs are in none of the folders (runs {}{}); "
                    "give every shard's folder",
                    count, first.num_points, missing, count > 10 ? ", ..." : ""));
  }

  Manifest merged = first;
  merged.shard = Shard{};
  merged.runs.clear();
  std::filesystem::create_directories(out / "runs");
  for (const auto& [index, entry] : chosen) {
    const auto& [record, input] = entry;
    const std::filesystem::path from = inputs[input] / "runs" / record.dir;
    const std::filesystem::path to = out / "runs" / record.dir;
    if (!SamePath(from, to) && std::filesystem::exists(from)) {
      std::filesystem::remove_all(to);
      std::filesystem::copy(from, to, std::filesystem::copy_options::recursive);
    }
    merged.runs.push_back(record);
  }
  WriteManifest(out, merged);
  WriteFileAtomic(out / "results.csv", BuildResultsTable(merged, out).ToCsv());
  return merged;
}

}  // namespace shoal::batch
