// Every shipped sweep file (scenes/sweeps/*.toml) plans: its [sweep] section is valid and each
// generated point scene passes the engine's scene loader, as `shoal batch` checks up front.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/scene_loader.h"
#include "tests/batch/test_util.h"
#include "tools/batch/batch_plan.h"

namespace shoal::batch {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> ShippedSweeps() {
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator("scenes/sweeps"))
    if (entry.is_regular_file() && entry.path().extension() == ".toml")
      paths.push_back(entry.path().generic_string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(ShippedSweeps, TheTwoHundredRunSweepExists) {
  const auto paths = ShippedSweeps();
  EXPECT_NE(std::find(paths.begin(), paths.end(), "scenes/sweeps/part3_triangle_k2_sweep.toml"),
            paths.end());
}

TEST(ShippedSweeps, EveryPointSceneLoads) {
  for (const std::string& path : ShippedSweeps()) {
    testing::TempDir tmp;
    int validated = 0;
    const BatchPlan plan = PlanBatch(path, tmp.path() / "out", Shard{},
                                     [&](const std::string& text, const std::string& name) {
                                       engine::ParseScene(text, name);
                                       ++validated;
                                     });
    EXPECT_GT(plan.manifest.runs.size(), 0u) << path;
    EXPECT_EQ(static_cast<size_t>(validated), plan.manifest.runs.size()) << path;
    EXPECT_EQ(plan.pending.size(), plan.manifest.runs.size()) << path;
  }
}

TEST(ShippedSweeps, TheK2SweepHasTwoHundredRuns) {
  testing::TempDir tmp;
  const BatchPlan plan = PlanBatch("scenes/sweeps/part3_triangle_k2_sweep.toml",
                                   tmp.path() / "out", Shard{}, nullptr);
  EXPECT_EQ(plan.manifest.runs.size(), 200u);  // 20 k2 values x 10 seeds (the scene's comment)
}

}  // namespace
}  // namespace shoal::batch
