#include "tools/batch/manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"

namespace shoal::batch {
namespace {
constexpr int kManifestFormat = 1;
constexpr const char* kManifestFile = "manifest.json";
}  // namespace

std::string ManifestToText(const Manifest& m) {
  nlohmann::ordered_json json;
  json["format"] = kManifestFormat;
  json["sweep_file"] = m.sweep_file;
  json["sweep_id"] = m.sweep_id;
  json["num_points"] = m.num_points;
  json["parameters"] = m.parameters;
  json["has_seed"] = m.has_seed;
  json["shard"] = m.shard.ToString();
  json["plot"] = {{"x", m.plot_x}, {"y", m.plot_y}};
  json["runs"] = nlohmann::ordered_json::array();
  for (const RunRecord& r : m.runs) json["runs"].push_back(ToJson(r));
  return json.dump(2) + "\n";
}

Manifest ManifestFromText(const std::string& text, const std::string& where) {
  nlohmann::ordered_json json;
  try {
    json = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", where, e.what()));
  }
  if (!json.is_object() || json.value("format", 0) != kManifestFormat) {
    throw InputError(
        fmt::format("{}: not a shoal batch manifest (format {})", where, kManifestFormat));
  }
  Manifest m;
  try {
    m.sweep_file = json.at("sweep_file").get<std::string>();
    m.sweep_id = json.at("sweep_id").get<std::string>();
    m.num_points = json.at("num_points").get<size_t>();
    m.parameters = json.at("parameters").get<std::vector<std::string>>();
    m.has_seed = json.at("has_seed").get<bool>();
    m.shard = ParseShard(json.at("shard").get<std::string>());
    m.plot_x = json.at("plot").at("x").get<std::string>();
    m.plot_y = json.at("plot").at("y").get<std::string>();
    for (const auto& run : json.at("runs")) {
      m.runs.push_back(RunRecordFromJson(run, fmt::format("{}: run #{}", where, m.runs.size())));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: {}", where, e.what()));
  }
  std::sort(m.runs.begin(), m.runs.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.index < b.index; });
  return m;
}

Manifest ReadManifest(const std::filesystem::path& results_dir) {
  const std::filesystem::path path = results_dir / kManifestFile;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("{}: cannot read (not a batch result folder?)", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return ManifestFromText(text.str(), path.string());
}

void WriteManifest(const std::filesystem::path& results_dir, const Manifest& manifest) {
  WriteFileAtomic(results_dir / kManifestFile, ManifestToText(manifest));
}

}  // namespace shoal::batch
