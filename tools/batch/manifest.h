#pragma once
/// RESULTS/manifest.json: the index of a batch. It names the sweep (an id over all run hashes,
/// so shards of one sweep can be recognised and merged), the swept parameters, the shard, and
/// one RunRecord per run of this result folder, sorted by index. Rewritten atomically while the
/// batch progresses; each run folder's run.json stays the ground truth for resuming.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/batch/run_record.h"
#include "tools/batch/shard.h"

namespace shoal::batch {

/// Contents of manifest.json.
struct Manifest {
  std::string sweep_file;               ///< the scene file with the [sweep], as given
  std::string sweep_id;                 ///< HexDigest of all runs' scene hashes in index order
  size_t num_points = 0;                ///< runs in the whole sweep (all shards)
  std::vector<std::string> parameters;  ///< swept paths, in sweep order
  bool has_seed = false;                ///< whether runs carry a seed
  Shard shard;                          ///< which part of the sweep this folder holds
  std::string plot_x, plot_y;           ///< [sweep.plot] request, empty if none
  std::vector<RunRecord> runs;          ///< sorted by index
};

/// JSON text of `manifest` (2-space indented).
std::string ManifestToText(const Manifest& manifest);
/// Parses manifest text; throws InputError naming `where` when it is not a manifest.
Manifest ManifestFromText(const std::string& text, const std::string& where);
/// Reads `results_dir`/manifest.json; throws InputError when missing or invalid.
Manifest ReadManifest(const std::filesystem::path& results_dir);
/// Writes `results_dir`/manifest.json atomically.
void WriteManifest(const std::filesystem::path& results_dir, const Manifest& manifest);

}  // namespace shoal::batch
