#pragma once
/// What a batch has to do: the sweep file expanded into runs (scene text, hash, folder), the
/// runs of this shard that a previous batch already finished (their run.json says complete
/// for the same scene hash and summary.json is there), and the rest, which run now.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tools/batch/manifest.h"
#include "tools/batch/run_pool.h"
#include "tools/batch/shard.h"

namespace shoal::batch {

/// Checks one generated point scene (e.g. with the engine's scene loader) and throws
/// InputError when it is invalid. `name` identifies the point in the message.
using SceneValidator = std::function<void(const std::string& text, const std::string& name)>;

/// The runs of one batch invocation.
struct BatchPlan {
  std::filesystem::path results_dir;              ///< absolute
  Manifest manifest;                              ///< header and this shard's runs, by index
  std::vector<std::string> scene_texts;           ///< parallel to manifest.runs
  std::vector<size_t> pending;                    ///< positions in manifest.runs still to run
  std::vector<std::filesystem::path> stale_dirs;  ///< older folders of these indices (other hash)

  /// The job for manifest.runs[position].
  RunJob Job(size_t position) const;
  /// Position in manifest.runs of run `index`; SHOAL_CHECKs that it belongs to the plan.
  size_t Position(size_t index) const;
};

/// Reads `sweep_file` (a scene with a [sweep] section), validates it, expands it, keeps the
/// runs of `shard`, runs `validate` on each of their scenes, and looks in `results_dir` for
/// runs already finished. Throws InputError (TOML syntax with file:line:col, bad [sweep],
/// invalid point scene) before anything is written.
BatchPlan PlanBatch(const std::filesystem::path& sweep_file,
                    const std::filesystem::path& results_dir,
                    const Shard& shard,
                    const SceneValidator& validate);

/// Writes manifest.json and results.csv of `plan` atomically.
void WriteBatchOutputs(const BatchPlan& plan);

}  // namespace shoal::batch
