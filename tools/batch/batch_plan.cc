#include "tools/batch/batch_plan.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "tools/batch/hash.h"
#include "tools/batch/results_table.h"
#include "tools/batch/sweep_expand.h"

namespace shoal::batch {
namespace {

toml::table ParseSceneFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path.string(), 0, 0}, "cannot read the sweep file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string contents = text.str();
  try {
    return toml::parse(std::string_view(contents), path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(SourceLocation{path.string(), static_cast<int>(e.source().begin.line),
                                    static_cast<int>(e.source().begin.column)},
                     "TOML syntax error: " + std::string(e.description()));
  }
}

std::string PointLabel(const SweepSpec& spec, const SweepPoint& point) {
  std::string label = fmt::format("sweep point {}", point.index);
  for (size_t p = 0; p < spec.parameters.size(); ++p) {
    label += fmt::format("{} {} = {}", p ? "," : ":", spec.parameters[p].path.text,
                         FormatSweepValue(point.values[p]));
  }
  if (point.seed)
    label += fmt::format("{} seed = {}", spec.parameters.empty() ? ":" : ",", *point.seed);
  return label;
}

}  // namespace

RunJob BatchPlan::Job(size_t position) const {
  const RunRecord& record = manifest.runs.at(position);
  return RunJob{results_dir / "runs" / record.dir, scene_texts.at(position), record};
}

size_t BatchPlan::Position(size_t index) const {
  // Runs are sorted by index; a shard holds every n-th index.
  const size_t position = index / static_cast<size_t>(manifest.shard.n);
  SHOAL_CHECK(position < manifest.runs.size() && manifest.runs[position].index == index)
      << "run " << index << " is not in this plan";
  return position;
}

BatchPlan PlanBatch(const std::filesystem::path& sweep_file,
                    const std::filesystem::path& results_dir,
                    const Shard& shard,
                    const SceneValidator& validate) {
  const toml::table scene = ParseSceneFile(sweep_file);
  const SweepSpec spec = ParseSweepSpec(scene, sweep_file.string());
  const std::vector<SweepPoint> points = ExpandSweep(spec);

  BatchPlan plan;
  plan.results_dir = std::filesystem::absolute(results_dir);
  Manifest& m = plan.manifest;
  m.sweep_file = sweep_file.string();
  m.num_points = points.size();
  for (const SweepParameter& p : spec.parameters) m.parameters.push_back(p.path.text);
  m.has_seed = spec.seed_path.has_value();
  m.shard = shard;
  if (spec.plot) {
    m.plot_x = spec.plot->x;
    m.plot_y = spec.plot->y;
  }

  // Scene text and hash of every point (the sweep id covers all shards); validation and
  // bookkeeping only for this shard's points.
  std::string all_hashes;
  for (const SweepPoint& point : points) {
    std::string text = PointScene(scene, spec, point);
    const std::string hash = HexDigest(Fnv1a64(text));
    all_hashes += hash;
    if (!shard.Contains(point.index)) continue;
    if (validate) {
      try {
        validate(text, fmt::format("generated scene of point {}", point.index));
      } catch (const InputError& e) {
        const SourceLocation where = spec.parameters.empty() ? SourceLocation{spec.file, 0, 0}
                                                             : spec.parameters.front().where;
        throw InputError(
            where, fmt::format("{} gives an invalid scene: {}", PointLabel(spec, point), e.what()));
      }
    }
    RunRecord record;
    record.index = point.index;
    record.scene_hash = hash;
    record.dir = RunDirName(point.index, points.size(), hash);
    for (const SweepValue& v : point.values) record.values.push_back(FormatSweepValue(v));
    record.replicate = point.replicate;
    record.seed = point.seed;
    m.runs.push_back(std::move(record));
    plan.scene_texts.push_back(std::move(text));
  }
  m.sweep_id = HexDigest(Fnv1a64(all_hashes));

  // What earlier batches left in the result folder.
  const std::filesystem::path runs_dir = plan.results_dir / "runs";
  for (size_t pos = 0; pos < m.runs.size(); ++pos) {
    RunRecord& record = m.runs[pos];
    const std::filesystem::path dir = runs_dir / record.dir;
    const auto previous = ReadRunRecord(dir);
    const bool finished = previous && previous->status == RunStatus::kComplete &&
                          previous->scene_hash == record.scene_hash &&
                          previous->index == record.index &&
                          std::filesystem::exists(dir / "summary.json");
    if (finished) {
      record = *previous;
    } else {
      if (previous) {
        // Unfinished (running = the batch died, interrupted, failed): keep what it says until
        // it runs again.
        record.status =
            previous->status == RunStatus::kRunning ? RunStatus::kInterrupted : previous->status;
        record.exit_code = previous->exit_code;
        record.signal = previous->signal;
        record.error = previous->error;
      }
      plan.pending.push_back(pos);
    }
  }
  std::error_code ec;
  if (std::filesystem::is_directory(runs_dir, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(runs_dir)) {
      const std::string name = entry.path().filename().string();
      const size_t dash = name.find('-');
      if (dash == std::string::npos || dash == 0) continue;
      size_t index = 0;
      try {
        index = std::stoul(name.substr(0, dash));
      } catch (const std::exception&) {
        continue;
      }
      if (index >= m.num_points || !shard.Contains(index)) continue;
      if (name != m.runs[plan.Position(index)].dir) plan.stale_dirs.push_back(entry.path());
    }
  }
  return plan;
}

void WriteBatchOutputs(const BatchPlan& plan) {
  WriteManifest(plan.results_dir, plan.manifest);
  WriteFileAtomic(plan.results_dir / "results.csv",
                  BuildResultsTable(plan.manifest, plan.results_dir).ToCsv());
}

}  // namespace shoal::batch
