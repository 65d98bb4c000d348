#pragma once
/// `--set key=value` (shoal run / check / render) and Python's `overrides`: a scene key changed
/// before the scene is read, with every check of the loader applied to the new value.
///
/// The key is a dotted path as in the scene file: `field.cell_size`, `simulation.duration`,
/// `device.D2.oscillator.k2` (an entry of an array of tables is picked by its `name`, or by
/// its 0-based index: `device.0.clock.period`), `tank.size` (a whole array value). Tables and
/// keys that the file does not write are created (the value then replaces the default). The
/// value is TOML: `0.005`, `true`, `"hardware"`, `[1.0, 0.5, 0.3]`.
///
/// Messages about an overridden value cite `--set key=value` instead of a line of the file.

#include <string>
#include <toml++/toml.h>
#include <vector>

namespace shoal::engine {

struct SceneOverride {
  std::string key;    ///< dotted path
  std::string value;  ///< TOML value text
};

/// Parses "key=value" (the text of one `--set`). Throws InputError naming `--set`.
SceneOverride ParseOverride(const std::string& text);

/// Applies `o` to the parsed scene `doc`. Throws InputError ("--set key=value: ...") for a
/// value that is not TOML or a path that does not lead to a key (an array entry that does not
/// exist, a path through a value).
void ApplyOverride(toml::table& doc, const SceneOverride& o);

}  // namespace shoal::engine
