#include "tools/scene_args.h"

namespace shoal::tools {

engine::SceneSpec LoadSceneWithSets(const std::string& path, const std::vector<std::string>& sets) {
  engine::SceneLoadOptions options;
  for (const std::string& s : sets) options.overrides.push_back(engine::ParseOverride(s));
  return engine::LoadScene(path, options);
}

}  // namespace shoal::tools
