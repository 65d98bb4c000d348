#pragma once
/// Dotted paths into a parsed scene (toml::table), the way a sweep names the keys it varies.
///
/// A path is a list of segments separated by '.': `oscillator.k2`, `tank.conductivity`,
/// `devices.D2.position.x`. Each segment is resolved against the node reached so far:
/// - in a table, the segment is a key;
/// - in an array, the segment is a decimal index (`devices.0`), or the `name` of a table
///   element (`devices.D2` picks the entry of `[[devices]]` whose `name = "D2"`), or, in a
///   numeric array of 2 or 3 entries (a vector such as `position = [0.1, 0.2, 0.0]`), one of
///   the components `x`, `y`, `z`.
/// The path must end on a scalar (integer, real, boolean or string) that exists in the scene.

#include <toml++/toml.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "tools/batch/sweep_value.h"

namespace shoal::batch {

/// One resolved step: a key in a table, or an index in an array.
struct PathStep {
  bool is_index = false;
  std::string key;   ///< table key (when !is_index)
  size_t index = 0;  ///< array index (when is_index)
};

/// A dotted path resolved against a scene: the steps from the root to a scalar.
struct TomlPath {
  std::string text;                                     ///< the path as the user wrote it
  std::vector<PathStep> steps;                          ///< one per segment
  toml::node_type target_type = toml::node_type::none;  ///< type of the scalar it names
};

/// Resolves `dotted` against `root`. Throws InputError at `where` naming the first segment that
/// does not resolve, what exists there, and the nearest existing name ("did you mean ...").
TomlPath ResolveTomlPath(const toml::table& root,
                         std::string_view dotted,
                         const SourceLocation& where);

/// The node `path` names in `root` (a table of the same shape as the one it was resolved
/// against), or nullptr when the shape differs.
const toml::node* NodeAtPath(const toml::table& root, const TomlPath& path);

/// Replaces the scalar at `path` in `root` by `value` (an integer target takes an int64_t,
/// a real target a double, ...; the caller has checked the types). SHOAL_CHECKs the path.
void AssignAtPath(toml::table& root, const TomlPath& path, const SweepValue& value);

/// The candidate closest to `name` in edit distance when it is close enough to be a likely
/// typo (distance <= max(2, |name| / 3)); empty when none is.
std::string NearestName(std::string_view name, const std::vector<std::string>& candidates);

/// Source location of `node` in `file` (line and column from toml++).
SourceLocation LocationOf(const toml::node& node, const std::string& file);

}  // namespace shoal::batch
