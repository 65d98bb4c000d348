// The per-tick device interface (oscillators/perception/device_perception.h) as the engine
// will call it, fed by the testbed.
#include "oscillators/perception/device_perception.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "tests/oscillators/perception/scenario.h"

namespace shoal::osc::perception {
namespace {

// The spec a device builds from what it knows (as the engine will fill it).
DevicePerceptionSpec SpecFor(const testbed::Testbed& tb, int i, double alpha, double k2) {
  DevicePerceptionSpec s;
  s.alpha = alpha;
  s.k2 = k2;
  s.receiver = tb.ReplicaSpec(i);
  s.calibration = tb.Replay(i);
  s.k1_positive = tb.calibration(i).k1_positive;
  s.k1_negative = tb.calibration(i).k1_negative;
  s.calibration_residual_rms = tb.calibration(i).residual_rms;
  return s;
}

std::map<std::string, PerceptionValue> ByName(const std::vector<PerceptionValue>& v) {
  std::map<std::string, PerceptionValue> m;
  for (const PerceptionValue& p : v) {
    m[std::string(p.quantity) + (p.index >= 0 ? "_" + std::to_string(p.index) : "")] = p;
  }
  return m;
}

TEST(DevicePerception, GivesCouplingSumNeighboursAndObstacleForEveryDevice) {
  testbed::GroupScenario sc;
  sc.k2 = 0.2;
  sc.uniform_gain = 0.01;
  testbed::Testbed tb(testbed::ScenarioSpec(sc));
  const int m = tb.num_devices();
  std::vector<DevicePerceptionModel> models;
  std::vector<DevicePerceptionState> states;
  std::vector<DevicePerceptionWorkspace> ws;
  for (int i = 0; i < m; ++i) {
    DevicePerceptionSpec s = SpecFor(tb, i, 3.1, sc.k2);
    s.gain_per_neighbour = 0.01;
    models.emplace_back(s);
  }
  for (int i = 0; i < m; ++i) {
    states.push_back(MakeDevicePerceptionState(models[i]));
    ws.emplace_back(models[i]);
  }
  std::vector<double> truth(m);
  tb.Run(2.0, [&](const testbed::TestbedTick& t) {
    StepDevicePerception(models[t.device], states[t.device], ws[t.device], t.sample);
    truth[t.device] = t.coupling_sum;
  });
  std::vector<PerceptionValue> values;
  for (int i = 0; i < m; ++i) {
    ReadDevicePerception(models[i], states[i], &values);
    const auto v = ByName(values);
    ASSERT_TRUE(v.at("coupling_sum").valid);
    EXPECT_NEAR(v.at("coupling_sum").estimate, truth[i], 0.02 * std::abs(truth[i]));  // 5 sd
    EXPECT_TRUE(v.at("neighbours").valid);
    EXPECT_EQ(v.at("neighbours").estimate, m - 1);
    EXPECT_TRUE(v.at("obstacle").valid);
    EXPECT_EQ(v.at("obstacle").estimate, 0.0);
    EXPECT_TRUE(v.count("coupling_sum_ratio"));
    EXPECT_NEAR(v.at("total_gain").estimate, 1.16 + truth[i], 5e-3);
    // The self path recovered from k1 is the testbed's g_ii within its calibration error.
    EXPECT_NEAR(models[i].self_path().self_gain, 1.16,
                5 * models[i].self_path().self_gain_std_error);
  }
}

TEST(DevicePerception, WithBeatsItCountsTheOtherClocks) {
  testbed::TestbedSpec spec;
  const double offsets[3] = {0.0, 0.3, -0.7};
  for (int i = 0; i < 3; ++i) {
    testbed::TestbedDevice d = testbed::DefaultDevice(0.0);
    d.frequency_offset = offsets[i];
    d.start_time = 0.4e-3 * i;
    spec.devices.push_back(d);
  }
  spec.g = testbed::DipoleSheetGains(testbed::GridPositions(3, 3, 0.15), 1.16, 0.05, 0.15);
  testbed::Testbed tb(spec);
  DevicePerceptionSpec s = SpecFor(tb, 0, 3.1, 0.0);
  s.beats = true;
  const DevicePerceptionModel model(s);
  DevicePerceptionState st = MakeDevicePerceptionState(model);
  DevicePerceptionWorkspace ws(model);
  tb.Run(55.0, [&](const testbed::TestbedTick& t) {
    if (t.device == 0) StepDevicePerception(model, st, ws, t.sample);
  });
  std::vector<PerceptionValue> values;
  ReadDevicePerception(model, st, &values);
  const auto v = ByName(values);
  EXPECT_FALSE(v.count("coupling_sum_ratio"));  // k2 = 0: no ratio estimate
  ASSERT_TRUE(v.at("beat_clocks").valid);
  EXPECT_EQ(v.at("beat_clocks").estimate, 2.0);
  EXPECT_EQ(v.at("neighbours").estimate, 2.0);
  EXPECT_NEAR(v.at("clock_offset_0").estimate, 0.3, 0.01);
  EXPECT_NEAR(v.at("clock_offset_1").estimate, 0.7, 0.01);
  // k2 = 0 and aligned periods aside, the coupling sum still works on the in-phase part? No:
  // the partners beat; its estimate is not asserted here.
}

}  // namespace
}  // namespace shoal::osc::perception
