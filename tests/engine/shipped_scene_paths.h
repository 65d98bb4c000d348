#pragma once
// The shipped scene files (scenes/**.toml) that `shoal run` takes, sorted. scenes/sweeps/
// holds sweep files for `shoal batch`, checked by tests/batch/shipped_sweeps_test.cc.
// Tests run with the repository root as the working directory (tests/CMakeLists.txt).

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace shoal::engine::test_paths {

inline std::vector<std::string> ShippedScenePaths() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::recursive_directory_iterator("scenes"))
    if (entry.is_regular_file() && entry.path().extension() == ".toml" &&
        entry.path().generic_string().rfind("scenes/sweeps/", 0) != 0)
      paths.push_back(entry.path().generic_string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace shoal::engine::test_paths
