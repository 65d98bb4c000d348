// The coupling-sum estimator (oscillators/perception/coupling_estimator.h) against the truth
// of the testbed: devices with a known gain matrix g, the engine's receiver chain, its
// self-calibration and noise (tests/oscillators/perception/testbed.h).
#include "oscillators/perception/coupling_estimator.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "oscillators/perception/self_path.h"
#include "tests/oscillators/perception/testbed_defaults.h"

namespace shoal::osc::perception {
namespace {

using testbed::Testbed;
using testbed::TestbedSpec;
using testbed::TestbedTick;

// Estimator of device i as the device would set it up from its own calibration.
CouplingEstimatorSpec EstimatorFor(const Testbed& tb, int i) {
  CouplingEstimatorSpec es;
  es.receiver = tb.ReplicaSpec(i);
  es.self_gain = SelfPathFromSignK1(tb.Replay(i), tb.calibration(i).k1_positive,
                                    tb.calibration(i).k1_negative)
                     .self_gain;
  return es;
}

struct RunStats {
  std::vector<double> mean_rel_error;  // per device, over the second half
  std::vector<double> last_estimate, last_std_error, truth;
};

RunStats RunEstimators(const TestbedSpec& spec, double duration) {
  Testbed tb(spec);
  const int m = tb.num_devices();
  std::vector<CouplingEstimatorModel> models;
  std::vector<CouplingEstimatorState> states(m);
  for (int i = 0; i < m; ++i) models.emplace_back(EstimatorFor(tb, i));
  RunStats st;
  st.mean_rel_error.assign(m, 0.0);
  st.last_estimate.assign(m, 0.0);
  st.last_std_error.assign(m, 0.0);
  st.truth.assign(m, 0.0);
  std::vector<int> count(m, 0);
  tb.Run(duration, [&](const TestbedTick& t) {
    StepCouplingEstimator(models[t.device], states[t.device], t.sample);
    const CouplingEstimate e = ReadCouplingEstimator(models[t.device], states[t.device]);
    if (t.sample.time >= duration / 2) {
      st.mean_rel_error[t.device] +=
          e.valid ? std::abs(e.coupling_sum - t.coupling_sum) / std::abs(t.coupling_sum) : 1.0;
      ++count[t.device];
    }
    st.last_estimate[t.device] = e.coupling_sum;
    st.last_std_error[t.device] = e.std_error;
    st.truth[t.device] = t.coupling_sum;
  });
  for (int i = 0; i < m; ++i) st.mean_rel_error[i] /= std::max(1, count[i]);
  return st;
}

TEST(CouplingEstimator, SixDevicesWithTheHardwareChainAreWithinTenPercent) {
  TestbedSpec spec;
  for (int i = 0; i < 6; ++i) spec.devices.push_back(testbed::DefaultDevice(0.7));
  spec.g = testbed::DipoleSheetGains(testbed::GridPositions(6, 3, 0.15), 1.16, 0.05, 0.15);
  const RunStats st = RunEstimators(spec, 2.0);
  for (int i = 0; i < 6; ++i) {
    std::printf("device %d truth %.5f estimate %.5f se %.2e mean rel err %.4f\n", i, st.truth[i],
                st.last_estimate[i], st.last_std_error[i], st.mean_rel_error[i]);
    EXPECT_LT(st.mean_rel_error[i], 0.10) << i;
  }
}

}  // namespace
}  // namespace shoal::osc::perception
