#pragma once
/// results.csv: one row per run, sorted by run index, with the swept values, seed, status and
/// the run's summary.json metrics flattened into columns ("D1.period", "D1.ratio", ...).
///
/// Wall-clock data (keys named timings, timing, performance, host, hostname, date, seconds,
/// ending in "_seconds", or containing "wall") is left out, so the table is bitwise identical
/// whatever the order of the runs, the number of jobs or of machines; those keys stay in each run's
/// summary.json.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tools/batch/manifest.h"

namespace shoal::batch {

/// Flattened scalar metrics of one summary.json, in document order: objects join keys with
/// '.', the top-level "devices" collection (an object keyed by device name or an array of
/// objects with a "name") contributes "<name>.<key>", other arrays of named objects use the
/// name, arrays otherwise use the index. The top-level "status" and wall-clock keys are left
/// out. Reals use the shortest round-trip text.
std::vector<std::pair<std::string, std::string>> FlattenSummary(
    const nlohmann::ordered_json& summary);

/// True for keys whose values depend on the machine or the schedule (see the file comment).
bool IsWallClockKey(const std::string& key);

/// A table of strings with named columns.
struct ResultsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< each columns.size() long
  /// Index of `name` in columns, or -1.
  int Column(const std::string& name) const;
  /// RFC 4180 CSV ("\n" line ends; fields with , " or newlines quoted).
  std::string ToCsv() const;
};

/// Builds the table of `manifest`'s runs, reading summary.json from
/// `results_dir`/runs/<dir>/ for runs that have one. Columns: index, the swept paths,
/// replicate, seed, status, exit_code, the metrics (first-appearance order over runs by index;
/// a metric named like one of these columns gets the prefix "summary."), error (first line of
/// a run's error).
ResultsTable BuildResultsTable(const Manifest& manifest, const std::filesystem::path& results_dir);

}  // namespace shoal::batch
