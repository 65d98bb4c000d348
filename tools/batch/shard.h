#pragma once
/// Splitting a sweep over the tasks of a scheduler job array: shard K of N runs the points
/// whose index i satisfies i % N == K (interleaved, so shards get similar mixes of cheap and
/// expensive points). Shards write separate result folders, joined by `shoal batch --merge`.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace shoal::batch {

/// Shard K of N (0 <= K < N). The default {0, 1} is the whole sweep.
struct Shard {
  int k = 0;
  int n = 1;
  /// True when run `index` belongs to this shard.
  bool Contains(size_t index) const {
    return index % static_cast<size_t>(n) == static_cast<size_t>(k);
  }
  /// "K/N".
  std::string ToString() const;
};

/// Environment lookup (getenv by default; injectable for tests).
using EnvLookup = std::function<std::optional<std::string>(const std::string&)>;
/// The process environment.
std::optional<std::string> GetEnv(const std::string& name);

/// Parses "--shard" text: "K/N" with 0 <= K < N, or "auto/N", where K is taken from
/// SLURM_ARRAY_TASK_ID minus SLURM_ARRAY_TASK_MIN (so --array=0-3 and --array=1-4 both work).
/// Throws InputError starting with "--shard" for malformed text, out-of-range K, or a missing
/// SLURM_ARRAY_TASK_ID.
Shard ParseShard(const std::string& text, const EnvLookup& env = GetEnv);

}  // namespace shoal::batch
