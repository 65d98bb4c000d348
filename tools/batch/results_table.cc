#include "tools/batch/results_table.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include "tools/batch/sweep_value.h"

namespace shoal::batch {
namespace {

std::string ScalarText(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return v.dump();
  if (v.is_number_float()) return FormatReal(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

bool IsNamedObjectArray(const nlohmann::ordered_json& v) {
  if (!v.is_array() || v.empty()) return false;
  for (const auto& e : v) {
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string()) return false;
  }
  return true;
}

void Flatten(const nlohmann::ordered_json& v,
             const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  auto join = [&](const std::string& key) { return prefix.empty() ? key : prefix + "." + key; };
  if (v.is_object()) {
    for (const auto& [key, child] : v.items()) {
      if (IsWallClockKey(key)) continue;
      Flatten(child, join(key), out);
    }
  } else if (IsNamedObjectArray(v)) {
    for (const auto& e : v) {
      const std::string name = e["name"].get<std::string>();
      for (const auto& [key, child] : e.items()) {
        if (key == "name" || IsWallClockKey(key)) continue;
        Flatten(child, join(name + "." + key), out);
      }
    }
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) Flatten(v[i], join(std::to_string(i)), out);
  } else {
    out.emplace_back(prefix, ScalarText(v));
  }
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

bool IsWallClockKey(const std::string& key) {
  static const char* const kExact[] = {"timings", "timing",   "performance",
                                       "host",    "hostname", "date"};
  for (const char* k : kExact) {
    if (key == k) return true;
  }
  const std::string_view k(key);
  return k.find("wall") != std::string_view::npos || k == "seconds" ||
         (k.size() > 8 && k.substr(k.size() - 8) == "_seconds");
}

std::vector<std::pair<std::string, std::string>> FlattenSummary(
    const nlohmann::ordered_json& summary) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!summary.is_object()) return out;
  for (const auto& [key, child] : summary.items()) {
    if (key == "status" || IsWallClockKey(key)) continue;
    if (key == "devices") {
      if (child.is_object()) {
        for (const auto& [name, device] : child.items()) Flatten(device, name, out);
        continue;
      }
      if (IsNamedObjectArray(child)) {
        for (const auto& device : child) {
          const std::string name = device["name"].get<std::string>();
          for (const auto& [k, value] : device.items()) {
            if (k == "name" || IsWallClockKey(k)) continue;
            Flatten(value, name + "." + k, out);
          }
        }
        continue;
      }
    }
    Flatten(child, key, out);
  }
  return out;
}

int ResultsTable::Column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string ResultsTable::ToCsv() const {
  std::string out;
  auto line = [&](const std::vector<std::string>& fields) {
    for (size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + CsvField(fields[i]);
    out += "\n";
  };
  line(columns);
  for (const auto& row : rows) line(row);
  return out;
}

ResultsTable BuildResultsTable(const Manifest& manifest, const std::filesystem::path& results_dir) {
  // Metrics of every run that wrote a summary, and the union of their names.
  std::vector<std::vector<std::pair<std::string, std::string>>> metrics(manifest.runs.size());
  std::vector<std::string> metric_names;
  std::map<std::string, size_t> metric_index;
  for (size_t r = 0; r < manifest.runs.size(); ++r) {
    const RunRecord& run = manifest.runs[r];
    if (run.status != RunStatus::kComplete && run.status != RunStatus::kIncomplete) continue;
    std::ifstream in(results_dir / "runs" / run.dir / "summary.json", std::ios::binary);
    if (!in) continue;
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::ordered_json summary;
    try {
      summary = nlohmann::ordered_json::parse(text.str());
    } catch (const nlohmann::json::exception&) {
      continue;  // ClassifyRun already recorded the run as failed
    }
    metrics[r] = FlattenSummary(summary);
    for (const auto& [name, value] : metrics[r]) {
      if (metric_index.emplace(name, metric_names.size()).second) metric_names.push_back(name);
    }
  }

  ResultsTable table;
  table.columns.push_back("index");
  for (const std::string& p : manifest.parameters) table.columns.push_back(p);
  for (const char* c : {"replicate", "seed", "status", "exit_code"}) table.columns.push_back(c);
  const size_t first_metric = table.columns.size();
  for (const std::string& m : metric_names) {
    // A metric named like one of the batch's columns (summary.json's "seed") keeps a prefix.
    const bool taken = std::find(table.columns.begin(), table.columns.begin() + first_metric, m) !=
                       table.columns.begin() + first_metric;
    table.columns.push_back(taken || m == "error" ? "summary." + m : m);
  }
  table.columns.push_back("error");

  for (size_t r = 0; r < manifest.runs.size(); ++r) {
    const RunRecord& run = manifest.runs[r];
    std::vector<std::string> row(table.columns.size());
    row[0] = std::to_string(run.index);
    for (size_t p = 0; p < manifest.parameters.size() && p < run.values.size(); ++p)
      row[1 + p] = run.values[p];
    size_t c = 1 + manifest.parameters.size();
    row[c++] = std::to_string(run.replicate);
    row[c++] = run.seed ? std::to_string(*run.seed) : "";
    row[c++] = ToString(run.status);
    row[c++] = std::to_string(run.exit_code);
    for (const auto& [name, value] : metrics[r]) row[first_metric + metric_index[name]] = value;
    row.back() = run.error.substr(0, run.error.find('\n'));
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace shoal::batch
