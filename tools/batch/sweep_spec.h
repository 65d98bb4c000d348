#pragma once
/// The `[sweep]` section of a scene file: which keys of the scene a batch varies, over which
/// values, how the parameters combine, and how many seeded replicates each point gets.
///
/// ```toml
/// [sweep]
/// mode = "product"          # or "zip" (all parameters the same length); default "product"
/// replicates = 10           # runs per point, seeds from shoal::StreamSeed; default 1
/// # seeds = [1, 2, 3]       # or: explicit seeds, one replicate each (excludes replicates)
/// # seed = 7                # base seed; default: the scene's own value at seed_path, else 0
/// # seed_path = "simulation.seed"  # key that receives each run's seed (this default is
///                                  # created when the scene leaves it out)
///
/// [[sweep.parameter]]
/// path = "oscillator.k2"                       # dotted path into the scene (toml_path.h)
/// values = [-0.3, -0.2, 0.1]                   # a value list, or
/// [[sweep.parameter]]
/// path = "tank.conductivity"
/// log = { start = 0.005, stop = 5.0, count = 4 }   # a log range, or
/// [[sweep.parameter]]
/// path = "swarm.count"
/// linear = { start = 2, stop = 20, count = 10 }    # a linear range (endpoints included)
///
/// [sweep.plot]                                  # optional: curve drawn after the batch
/// x = "swarm.count"                             # a swept path
/// y = "D1.ratio"                                # a results.csv metric column
/// ```
/// Everything is validated against the scene before any run starts; errors are InputError
/// with the file:line:col of the offending entry.

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "tools/batch/sweep_value.h"
#include "tools/batch/toml_path.h"

namespace shoal::batch {

/// How parameters combine into points.
enum class SweepMode {
  kProduct,  ///< every combination; the first parameter varies slowest
  kZip,      ///< the i-th values of all parameters together; equal lengths required
};

/// "product" / "zip".
const char* ToString(SweepMode mode);

/// One swept key and the values it takes, converted to the key's type in the scene.
struct SweepParameter {
  TomlPath path;                   ///< resolved against the base scene
  std::vector<SweepValue> values;  ///< at least one
  SourceLocation where;            ///< of the parameter's `path` entry
};

/// The optional `[sweep.plot]` request.
struct SweepPlot {
  std::string x;         ///< a swept path (validated)
  std::string y;         ///< a metric column of results.csv (checked after the runs)
  SourceLocation where;  ///< of the `y` entry
};

/// A validated sweep.
struct SweepSpec {
  std::string file;  ///< the scene file it came from
  SweepMode mode = SweepMode::kProduct;
  std::vector<SweepParameter> parameters;  ///< in file order; may be empty (replicates only)
  int replicates = 1;                      ///< runs per combination (>= 1)
  std::vector<int64_t> explicit_seeds;     ///< if non-empty: replicate r runs with seed [r]
  /// Key receiving each run's seed. Always set; the default `simulation.seed` may be absent
  /// from the scene (PointScene then creates it).
  std::optional<TomlPath> seed_path;
  uint64_t base_seed = 0;  ///< StreamSeed base when explicit_seeds is empty
  std::optional<SweepPlot> plot;

  /// Number of parameter combinations (product of lengths, or the common length for zip).
  size_t num_combinations() const;
  /// Number of runs: combinations times replicates.
  size_t num_points() const { return num_combinations() * static_cast<size_t>(replicates); }
};

/// Largest number of runs one sweep may describe (a typo like count = 1e7 fails early).
inline constexpr size_t kMaxSweepPoints = 1000000;

/// Parses and validates `scene["sweep"]` against the rest of `scene` (paths must exist, values
/// must fit the key's type, ranges must be valid). `file` names the scene in error messages.
/// Throws InputError when the section is missing or wrong.
SweepSpec ParseSweepSpec(const toml::table& scene, const std::string& file);

/// `count` values from `start` to `stop` inclusive, evenly spaced; the endpoints are exact.
std::vector<double> LinearRange(double start, double stop, int count);

/// `count` values from `start` to `stop` inclusive, evenly spaced in log (start, stop > 0);
/// the endpoints are exact.
std::vector<double> LogRange(double start, double stop, int count);

}  // namespace shoal::batch
