#pragma once
/// Writing a SceneSpec back as TOML: the resolved scene, every key with its value (defaults
/// filled in), in the layout of docs/scene-format.md. Loading the text gives an equal spec
/// (numbers are written in shortest round-trip form).

#include <string>

#include "engine/scene_spec.h"

namespace shoal::engine {

/// The resolved scene as TOML text. "auto" values stay "auto" (they resolve at run time).
std::string WriteResolvedScene(const SceneSpec& scene);

}  // namespace shoal::engine
