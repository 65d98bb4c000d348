#pragma once
/// From a validated sweep to its runs: the list of points (parameter values, replicate, seed)
/// in index order, and the scene file each point runs.

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/batch/sweep_spec.h"

namespace shoal::batch {

/// One run of a sweep.
struct SweepPoint {
  size_t index = 0;                ///< run index: combination * replicates + replicate
  size_t combination = 0;          ///< which parameter combination
  int replicate = 0;               ///< which replicate of that combination
  std::vector<SweepValue> values;  ///< one per SweepSpec::parameters entry
  std::optional<int64_t> seed;     ///< written to SweepSpec::seed_path, when there is one
};

/// All runs of `spec` in index order. In product mode the first parameter varies slowest;
/// replicates vary fastest. Seeds depend on (combination, replicate) only (RunSeed), never on
/// the schedule.
std::vector<SweepPoint> ExpandSweep(const SweepSpec& spec);

/// Seed of replicate `replicate` of combination `combination`: the explicit seed when the
/// sweep lists seeds, otherwise StreamSeed(base_seed, {combination, replicate}) >> 1 (63 bits,
/// so it is a non-negative TOML integer).
int64_t RunSeed(const SweepSpec& spec, size_t combination, int replicate);

/// The TOML text of the scene `point` runs: `scene` without its [sweep] table, with the swept
/// values and the seed assigned. The text depends only on the scene and the point, so its hash
/// identifies the run.
std::string PointScene(const toml::table& scene, const SweepSpec& spec, const SweepPoint& point);

}  // namespace shoal::batch
