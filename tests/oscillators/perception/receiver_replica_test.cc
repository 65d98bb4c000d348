// The device's receiver replica (oscillators/perception/receiver_replica.h) against the
// engine's high-pass filter (engine/hardware_chain.h) and the closed-form square-wave response.
#include "oscillators/perception/receiver_replica.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/random.h"
#include "engine/hardware_chain.h"

namespace shoal::osc::perception {
namespace {

// Drives the engine's HighPassFilter with the same pulses and returns the output at each read.
std::vector<double> EngineReads(const ReceiverReplicaSpec& r,
                                const std::vector<double>& ticks,
                                const std::vector<double>& e) {
  engine::HighPassFilter hp(r.highpass_cutoff);
  std::vector<double> out;
  for (size_t k = 0; k < ticks.size(); ++k) {
    const double t = ticks[k];
    hp.SetInput(t, e[k]);
    const double next = k + 1 < ticks.size() ? ticks[k + 1] : t + r.period;
    const bool rz = r.pulse_duration < next - t;
    const double read = t + r.read_delay;
    if (rz && t + r.pulse_duration <= read) hp.SetInput(t + r.pulse_duration, 0.0);
    out.push_back(hp.Output(read));
    if (rz && t + r.pulse_duration > read) hp.SetInput(t + r.pulse_duration, 0.0);
  }
  return out;
}

TEST(ReceiverReplica, MatchesTheEngineHighPassForHeldAndShortPulses) {
  Rng rng(3);
  for (double pulse : {2e-3, 1e-3, 5e-5}) {
    for (double delay : {0.0, 1e-4, 1.5e-3}) {
      ReceiverReplicaSpec spec;
      spec.pulse_duration = pulse;
      spec.read_delay = delay;
      const ReceiverReplicaModel model(spec);
      std::vector<double> ticks, e;
      double t = 0.01;
      for (int k = 0; k < 300; ++k) {
        ticks.push_back(t);
        e.push_back(rng.Uniform(-0.2, 0.2));
        t += spec.period * (1.0 + 1e-3 * rng.Normal());  // a little jitter
      }
      const std::vector<double> ref = EngineReads(spec, ticks, e);
      ReceiverReplicaState s;
      for (size_t k = 0; k < ticks.size(); ++k) {
        const double h = StepReceiverReplica(model, s, ticks[k], e[k]);
        // Both integrate the same exact exponentials; differences are rounding.
        ASSERT_NEAR(h, ref[k], 1e-13) << "pulse " << pulse << " delay " << delay << " k " << k;
      }
    }
  }
}

TEST(ReceiverReplica, PeriodTwoResponseIsTheSquareWaveClosedForm) {
  // Held pulses: steady state of a +-1 square wave of half-period T through a first-order
  // high-pass, s after an edge: 2 exp(-s/tau) / (1 + exp(-T/tau)).
  ReceiverReplicaSpec spec;
  const ReceiverReplicaModel model(spec);
  const double tau = 1.0 / (2 * M_PI * 16.0), T = spec.period;
  for (double s : {0.0, 1e-4, 1e-3, 1.9e-3}) {
    const double exact = 2 * std::exp(-s / tau) / (1 + std::exp(-T / tau));
    EXPECT_NEAR(PeriodTwoResponse(model, s), exact, 1e-12) << s;
  }
  EXPECT_NEAR(PartnerLagFactor(model, 1.5e-3), std::exp(-(1.5e-3 - 1e-4) / tau), 1e-12);
  // Mean of exp(-(s - d)/tau) over s in [0, T): tau (1 - exp(-T/tau)) / T * exp(d/tau); the
  // 64-point midpoint rule errs by T^2/(24*64^2 tau^2) ~ 4e-7 relative.
  const double mean = tau * (1 - std::exp(-T / tau)) / T * std::exp(1e-4 / tau);
  EXPECT_NEAR(UniformLagFactor(model), mean, 1e-6);
}

TEST(ReceiverReplica, WithoutHighPassTheReplicaIsTheEmission) {
  ReceiverReplicaSpec spec;
  spec.highpass_cutoff = 0.0;
  const ReceiverReplicaModel model(spec);
  ReceiverReplicaState s;
  EXPECT_DOUBLE_EQ(StepReceiverReplica(model, s, 0.0, 0.08), 0.08);
  EXPECT_DOUBLE_EQ(StepReceiverReplica(model, s, 2e-3, -0.12), -0.12);
  EXPECT_DOUBLE_EQ(PartnerLagFactor(model, 1e-3), 1.0);
}

TEST(ReceiverReplica, GainFactorsAverageToOne) {
  ReceiverReplicaSpec spec;
  spec.gain_positive = 1.3;
  spec.gain_negative = 0.3;
  const ReceiverReplicaModel model(spec);
  EXPECT_DOUBLE_EQ(model.GainFactor(true), 1.625);
  EXPECT_DOUBLE_EQ(model.GainFactor(false), 0.375);
}

TEST(ReceiverReplica, BadSettingsAreRejected) {
  ReceiverReplicaSpec spec;
  spec.read_delay = spec.period;
  EXPECT_THROW(spec.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::osc::perception
