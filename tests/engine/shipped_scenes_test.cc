// Every shipped scene (scenes/**.toml) loads, validates, survives a write/reload round trip,
// and opens with the comment the style asks for: what it shows and the command that runs it.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/engine/shipped_scene_paths.h"

#include "engine/scene_loader.h"
#include "engine/scene_writer.h"

namespace shoal::engine {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<std::string> ShippedScenes() { return test_paths::ShippedScenePaths(); }

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ShippedScenes, TheExpectedScenesExist) {
  const auto paths = ShippedScenes();
  for (const char* required :
       {"scenes/default.toml", "scenes/examples/minimal.toml",
        "scenes/examples/moving_obstacle.toml", "scenes/examples/swarm_10_auv.toml",
        "scenes/paper/part1_signal_vs_distance_wall.toml",
        "scenes/paper/part1_signal_vs_distance_middle.toml",
        "scenes/paper/part2_k1_calibration.toml", "scenes/paper/part3_desync_clocks.toml",
        "scenes/paper/part3_desync_10ms.toml", "scenes/paper/part3_triangle_10cm.toml",
        "scenes/paper/part3_triangle_15cm.toml", "scenes/paper/part3_triangle_25cm.toml",
        "scenes/paper/part3_inline.toml", "scenes/paper/part4_mirror_delayed_k2_pos.toml",
        "scenes/paper/part4_mirror_delayed_k2_neg.toml",
        "scenes/paper/part4_mirror_three_devices.toml",
        "scenes/paper/part4_mirror_nondelayed_20cm.toml",
        "scenes/paper/part4_mirror_nondelayed_5cm.toml",
        "scenes/paper/part5_current_mode_eis.toml"})
    EXPECT_NE(std::find(paths.begin(), paths.end(), required), paths.end()) << required;
}

class EveryShippedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryShippedScene, LoadsAndPassesGeometricValidation) {
  EXPECT_NO_THROW({
    try {
      LoadScene(GetParam());
    } catch (const InputError& e) {
      ADD_FAILURE() << e.what();
      throw;
    }
  });
}

TEST_P(EveryShippedScene, OpensWithWhatItShowsAndTheCommandThatRunsIt) {
  const std::string text = ReadText(GetParam());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.rfind("# ", 0), 0u) << "the first line must be a comment";
  // The header comment block: all leading lines starting with '#'.
  std::istringstream lines(text);
  std::string line, header;
  while (std::getline(lines, line) && !line.empty() && line[0] == '#') header += line + "\n";
  const fs::path p(GetParam());
  const std::string out = "out/" + p.stem().string();
  EXPECT_THAT(header, HasSubstr("shoal run " + GetParam() + " -o " + out));
  if (GetParam().find("scenes/paper/") == 0) {
    EXPECT_THAT(header, HasSubstr("fig:"));
  }
}

TEST_P(EveryShippedScene, RoundTripsThroughTheResolvedWriter) {
  const SceneSpec first = LoadScene(GetParam());
  const SceneSpec second = ParseScene(WriteResolvedScene(first), GetParam());
  EXPECT_TRUE(first == second) << WriteResolvedScene(first);
}

TEST_P(EveryShippedScene, IsShortEnoughForQuickChecks) {
  // Shipped scenes are demonstrations: at most a minute of simulated time each keeps a full
  // run of every scene in minutes on two cores.
  constexpr double kMaxDuration = 60.0;  // [s]
  EXPECT_LE(LoadScene(GetParam()).simulation.duration, kMaxDuration);
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryShippedScene, ::testing::ValuesIn(ShippedScenes()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace shoal::engine
