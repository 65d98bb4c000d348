#pragma once
/// `shoal batch --merge A B ... -o OUT`: joins the result folders of the shards of one sweep
/// (the same sweep id) into one folder with every run, its manifest and results.csv, which
/// then equals the results.csv of the same sweep run in one process.

#include <filesystem>
#include <vector>

#include "tools/batch/manifest.h"

namespace shoal::batch {

/// Merges `inputs` into `out` (which may be one of the inputs). Run folders are copied into
/// out/runs/. When an index appears in several inputs the complete one wins. Throws InputError
/// when an input is not a batch folder, the inputs come from different sweeps, or runs are
/// missing (listing them), before anything is written. Returns the merged manifest.
Manifest MergeResults(const std::vector<std::filesystem::path>& inputs,
                      const std::filesystem::path& out);

}  // namespace shoal::batch
