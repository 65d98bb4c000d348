// The paper's ratio estimator (oscillators/perception/ratio_estimator.h) on the networks of
// fig:Coll (oscillators/network.h: random gains g^j = e - Random(), eq:couplingTermRandom).
#include "oscillators/perception/ratio_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "common/error.h"
#include "common/random.h"
#include "oscillators/network.h"

namespace shoal::osc::perception {
namespace {

constexpr double kAlpha = 3.1;

TEST(RatioEstimator, RecoversTheTotalCouplingOfFigCollNetworks) {
  for (int m : {2, 5, 10, 15, 20}) {
    for (uint64_t seed : {1u, 2u}) {
      NetworkSpec spec;
      spec.num_devices = m;
      spec.alpha = kAlpha;
      spec.coupling = CouplingKind::kPerDipole;
      spec.random_gains = true;  // e = -0.01, Random() in [0, 3e-3)
      spec.gain_seed = seed;
      const NetworkModel model(spec);
      const double truth = std::accumulate(model.gains().begin(), model.gains().end(), 0.0);
      Eigen::VectorXd x0(m);
      Rng rng(seed + 100);
      for (int i = 0; i < m; ++i) x0[i] = rng.Uniform(0.0, 0.1);
      NetworkState st = MakeInitialState(model, x0);
      NetworkWorkspace ws(model);
      RatioEstimatorSpec es;
      es.form = SyncCouplingForm::kState;
      es.alpha = kAlpha;
      RatioEstimatorState est;
      for (int n = 0; n < 3000; ++n) {
        ASSERT_TRUE(Step(model, st, ws));
        StepRatioEstimator(es, est, st.x[0]);
      }
      const RatioEstimate e = ReadRatioEstimator(es, est);
      ASSERT_TRUE(e.valid) << m;
      // Noise-free, synchronised after ~20 steps: the tracker's means converge to the
      // cycle to rounding once the transient has decayed by (1 - 1/32)^1400.
      EXPECT_NEAR(e.coupling_sum, truth, 1e-9) << "m = " << m << " seed " << seed;
      // m from the mean gain e - 1.5e-3 (the "given per-device gain").
      const double m_hat = e.coupling_sum / (spec.gain_e - spec.gain_spread / 2);
      // sum of m uniform gains: sd sqrt(m) 3e-3/sqrt(12), i.e. 0.075 sqrt(m) devices.
      EXPECT_NEAR(m_hat, m, 4 * 0.075 * std::sqrt(m)) << m;
    }
  }
}

TEST(RatioEstimator, OutsideThePeriodTwoRangeItIsInvalid) {
  // m = 30 at e = -0.01: sum g^j ~ -0.345, beyond the transverse-stability limit -0.2565
  // (docs/paper-claims.md, fig:Coll1): the devices leave period two.
  NetworkSpec spec;
  spec.num_devices = 30;
  spec.alpha = kAlpha;
  spec.coupling = CouplingKind::kPerDipole;
  spec.random_gains = true;
  const NetworkModel model(spec);
  Eigen::VectorXd x0(30);
  Rng rng(5);
  for (int i = 0; i < 30; ++i) x0[i] = rng.Uniform(0.0, 0.1);
  NetworkState st = MakeInitialState(model, x0);
  NetworkWorkspace ws(model);
  RatioEstimatorSpec es;
  es.form = SyncCouplingForm::kState;
  RatioEstimatorState est;
  for (int n = 0; n < 5000; ++n) {
    ASSERT_TRUE(Step(model, st, ws));
    StepRatioEstimator(es, est, st.x[0]);
  }
  EXPECT_FALSE(ReadRatioEstimator(es, est).valid);
}

TEST(RatioEstimator, EmissionFormNeedsK2) {
  RatioEstimatorSpec es;
  es.form = SyncCouplingForm::kEmission;
  es.k2 = 0.0;
  EXPECT_THROW(es.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::osc::perception
