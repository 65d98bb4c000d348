// Every shipped scene runs through the coupled engine: a shortened run of each (a few physics
// steps, at least 60 ms so that every device ticks and current-mode RMS windows close)
// completes, records every device that is on at t = 0, and produces only finite numbers.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/shipped_scene_paths.h"

#include "engine/scene_loader.h"
#include "engine/simulation.h"

namespace shoal::engine {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> ShippedScenes() { return test_paths::ShippedScenePaths(); }

// The scene cut to `end` seconds: later events, field-map times and plot windows dropped.
SceneSpec Shortened(SceneSpec s, double end) {
  s.simulation.duration = end;
  std::erase_if(s.events, [&](const EventSpec& e) { return e.time > end; });
  for (FieldMapSpec& f : s.output.field_maps)
    std::erase_if(f.times, [&](double t) { return t > end; });
  std::erase_if(s.output.field_maps, [](const FieldMapSpec& f) { return f.times.empty(); });
  std::erase_if(s.output.plots, [&](const PlotSpec& p) { return p.from >= end; });
  for (PlotSpec& p : s.output.plots)
    if (p.to && *p.to > end) p.to = end;
  return s;
}

class ShippedSceneRun : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedSceneRun, AShortRunCompletesWithFiniteRecordings) {
  const SceneSpec full = LoadScene(GetParam());
  // Three physics steps, but at least 60 ms: more than one 50 ms RMS window (the shipped
  // current-mode window) and 30 device ticks of 2 ms.
  constexpr double kMinEnd = 0.06;  // [s]
  const double end = std::min(full.simulation.duration,
                              std::max(3 * full.simulation.dt, kMinEnd));
  Simulation sim(Shortened(full, end), RunOptions{});
  sim.Run(nullptr);
  const RunResult& r = sim.result();
  ASSERT_EQ(r.status, RunStatus::kComplete) << r.message;
  EXPECT_NEAR(r.sim_time, end, 1e-9);
  ASSERT_EQ(r.devices.size(), full.devices.size());
  for (size_t i = 0; i < full.devices.size(); ++i) {
    const DeviceSpec& d = full.devices[i];
    const DeviceRecord& rec = r.devices[i];
    if (d.enabled && d.mode == DeviceMode::kPotential) {
      EXPECT_FALSE(rec.x.empty()) << d.name << " never ticked";
    }
    for (const auto* series : {&rec.x, &rec.emitted, &rec.received, &rec.impedance})
      for (double v : *series) ASSERT_TRUE(std::isfinite(v)) << d.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedSceneRun, ::testing::ValuesIn(ShippedScenes()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace shoal::engine
