// The coupling-sum estimator (oscillators/perception/coupling_estimator.h) against the truth
// of the testbed: devices with a known gain matrix g, the engine's receiver chain, its
// self-calibration and noise (tests/oscillators/perception/testbed.h).
#include "oscillators/perception/coupling_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "common/error.h"
#include "tests/oscillators/perception/scenario.h"

namespace shoal::osc::perception {
namespace {

using testbed::GroupOutcome;
using testbed::GroupScenario;
using testbed::RunGroup;

TEST(CouplingEstimator, IdealChainAndEqualRowSumsGiveTheCouplingSumExactly) {
  // No high-pass, noise, offset or ADC rounding; every device receives the same G, so the
  // group synchronises exactly and the model holds exactly.
  GroupScenario s;
  s.ideal_chain = true;
  s.equal_row_sums = true;
  s.k2 = 0.7;
  const GroupOutcome o = RunGroup(s);
  for (const auto& d : o.devices) {
    // Rounding only: the fit sums ~500 products of O(0.1) values.
    EXPECT_NEAR(d.final_estimate, d.truth, 1e-9 * std::abs(d.truth) + 1e-12);
  }
}

TEST(CouplingEstimator, SixDevicesWithTheHardwareChainAreWithinTenPercent) {
  // The engine-phase target, on the testbed: 6 static devices in period-two motion, 2D-tank
  // own path, the engine's default chain with 5 mV noise, aligned clocks, k2 = 0.7; mean
  // relative error over the second half of a 2 s run (1000 ticks).
  for (uint64_t seed : {1u, 2u, 3u}) {
    GroupScenario s;
    s.seed = seed;
    s.k2 = 0.7;
    s.row_spacing = 0.15;  // 3 x 2 grid 0.15 m apart: G_i = 0.0185 (corners), 0.05 (middle)
    const GroupOutcome o = RunGroup(s);
    for (size_t i = 0; i < o.devices.size(); ++i) {
      EXPECT_LT(o.devices[i].mean_rel_error, 0.10) << "seed " << seed << " device " << i;
    }
  }
}

TEST(CouplingEstimator, ScatterMatchesTheReportedBound) {
  // Uniform gains (exact synchronisation): the spread of the final estimates over devices and
  // seeds must agree with the reported standard error (fit + calibration) within the
  // sampling error of a 36-sample sd (+-25%) and the calibration's dof (sigma_c from 48
  // samples with 2 fitted): [0.7, 1.4].
  std::vector<double> rel, se;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    GroupScenario s;
    s.seed = seed;
    s.k2 = 0.2;
    s.uniform_gain = 0.01;
    s.noise = 0.02;
    const GroupOutcome o = RunGroup(s);
    for (const auto& d : o.devices) {
      rel.push_back((d.final_estimate - d.truth) / d.truth);
      se.push_back(d.final_std_error / d.truth);
    }
  }
  const double mean = std::accumulate(rel.begin(), rel.end(), 0.0) / rel.size();
  double var = 0;
  for (double r : rel) var += (r - mean) * (r - mean);
  const double sd = std::sqrt(var / (rel.size() - 1));
  const double bound = std::accumulate(se.begin(), se.end(), 0.0) / se.size();
  EXPECT_GT(sd / bound, 0.7);
  EXPECT_LT(sd / bound, 1.4);
  EXPECT_LT(std::abs(mean), 3 * sd / std::sqrt(rel.size()) + 1e-3);  // no bias beyond 1e-3
}

TEST(CouplingEstimator, UnalignedClocksBreakTheModel) {
  // Start phases spread over 0.3 periods: some partners tick after the read and are seen one
  // tick late; the group cannot be in phase for every reader (docs/perception.md). The
  // estimate is then far off: this documents a limit, it does not bless it.
  GroupScenario s;
  s.k2 = 0.2;
  s.uniform_gain = 0.01;
  s.phase_spread = 0.3;
  const GroupOutcome o = RunGroup(s);
  EXPECT_GT(o.max_error(), 0.5);
}

TEST(CouplingEstimator, LagFactorsFollowTheTimingModel) {
  CouplingEstimatorSpec spec;
  EXPECT_DOUBLE_EQ(CouplingEstimatorModel(spec).partner_factor(), 1.0);
  spec.partner_timing = PartnerTiming::kGivenLag;
  spec.partner_lag = 1.1e-3;
  const double tau = 1.0 / (2 * M_PI * 16.0);
  EXPECT_NEAR(CouplingEstimatorModel(spec).partner_factor(), std::exp(-1e-3 / tau), 1e-12);
  spec.partner_lag = 5e-3;  // beyond the period
  EXPECT_THROW(spec.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::osc::perception
