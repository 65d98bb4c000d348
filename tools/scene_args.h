#pragma once
/// Scene loading shared by the commands that take a scene file: `--set key=value` overrides
/// (engine/scene_overrides.h) applied before the scene is read.

#include <string>
#include <vector>

#include "engine/scene_loader.h"

namespace shoal::tools {

/// Loads `path` with the `--set` texts applied in order. Throws InputError as LoadScene does.
engine::SceneSpec LoadSceneWithSets(const std::string& path, const std::vector<std::string>& sets);

/// The help text of the `--set` option.
inline constexpr const char* kSetHelp =
    "change a scene key before the run, e.g. --set field.cell_size=0.005 or "
    "--set device.D2.oscillator.k2=-0.1 (TOML value; repeatable)";

}  // namespace shoal::tools
