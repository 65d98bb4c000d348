#pragma once
/// Reading scene files (TOML, docs/scene-format.md) into a SceneSpec.
///
/// Every key is checked as it is read: type, range (value, unit and allowed range in the
/// message), enumerated names, unknown keys (with a did-you-mean suggestion), and the
/// cross-references between sections (device bodies, event targets, output devices). The
/// geometric checks (ValidateSceneGeometry, scene_validation.h) run last. Any problem throws
/// shoal::InputError whose message starts with "file:line:col: ".

#include <string>
#include <string_view>
#include <vector>

#include "engine/scene_overrides.h"
#include "engine/scene_spec.h"

namespace shoal::engine {

/// Options of LoadScene / ParseScene.
struct SceneLoadOptions {
  /// Run ValidateSceneGeometry after parsing (overlaps, electrodes in water, ...).
  bool validate_geometry = true;
  /// Keys changed before the scene is read (`--set`, engine/scene_overrides.h), in order.
  std::vector<SceneOverride> overrides;
};

/// Reads and validates the scene file at `path`. Throws InputError (unreadable file, syntax
/// error with file:line:col, any invalid key or setup).
SceneSpec LoadScene(const std::string& path, const SceneLoadOptions& options = {});

/// Parses and validates scene text; `source_name` names it in messages (e.g. the path).
SceneSpec ParseScene(std::string_view text,
                     const std::string& source_name,
                     const SceneLoadOptions& options = {});

}  // namespace shoal::engine
