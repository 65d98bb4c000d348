#include "oscillators/clock.h"

#include <cmath>

#include <gtest/gtest.h>

#include "oscillators/clocked_network.h"

namespace shoal::osc {
namespace {

TEST(Clock, TicksOfOffsetClockAreUniform) {
  ClockSpec c;
  c.period = 2e-3;
  c.frequency_offset = 0.2;  // 500.2 Hz
  c.start_time = 1e-3;
  const Clock clock(c);
  EXPECT_DOUBLE_EQ(clock.TickTime(0), 1e-3);
  EXPECT_NEAR(clock.TickTime(1000), 1e-3 + 1000.0 / 500.2, 1e-12);
}

TEST(Clock, DriftingClockPhaseReachesTickIndex) {
  // Phase f0 t + drift t^2 / 2 equals k at tick k.
  ClockSpec c;
  c.period = 2e-3;
  c.drift = 3.0;  // Hz/s
  const Clock clock(c);
  for (int64_t k : {1, 100, 10000}) {
    const double t = clock.TickTime(k);
    EXPECT_NEAR(500.0 * t + 1.5 * t * t, static_cast<double>(k), 1e-9);
  }
}

TEST(Clock, PulseReturnsToZeroOrHolds) {
  ClockSpec c;
  c.pulse_duration = 0.5e-3;
  const Clock rz(c);
  EXPECT_EQ(rz.Output(0.3, 0.0, 0.4e-3), 0.3);
  EXPECT_EQ(rz.Output(0.3, 0.0, 0.6e-3), 0.0);
  c.shape = PulseShape::kHold;
  const Clock hold(c);
  EXPECT_EQ(hold.Output(0.3, 0.0, 1.9e-3), 0.3);
}

TEST(Clock, BeatFormulasForPaperClocks) {
  // 500 Hz vs 500.2 Hz: 1/|f1 - f2| = 5 s; period-2 signal pattern 10 s.
  const double t1 = 1.0 / 500.0, t2 = 1.0 / 500.2;
  EXPECT_NEAR(TickBeatPeriod(t1, t2), 5.0, 1e-9);
  EXPECT_NEAR(PeriodTwoBeatPeriod(t1, t2), 10.0, 1e-9);
}

TEST(Clock, SimulatedTickOffsetWrapsAtTickBeatPeriod) {
  // Offset of clock 1's tick behind the latest tick of clock 2; it grows by |T1 - T2| per step
  // and drops by a full period once per beat. Measured wrap times must be spaced 1/|f1 - f2|.
  const Clock c1([] { ClockSpec s; s.period = 1.0 / 500.0; return s; }());
  const Clock c2([] { ClockSpec s; s.period = 1.0 / 500.2; s.start_time = 0.3e-3; return s; }());
  std::vector<double> wraps;
  double prev = -1;
  int64_t j = 0;
  for (int64_t k = 0; k < 20000; ++k) {
    const double t = c1.TickTime(k);
    while (c2.TickTime(j + 1) <= t) ++j;
    const double off = t - c2.TickTime(j);
    if (prev >= 0 && off < prev - 1e-3) wraps.push_back(t);  // clock 2 gained a tick
    prev = off;
  }
  ASSERT_GE(wraps.size(), 3u);
  constexpr double kTickJitter = 2.1e-3;  // a wrap is seen at the next tick of clock 1
  for (size_t i = 1; i < wraps.size(); ++i) {
    EXPECT_NEAR(wraps[i] - wraps[i - 1], TickBeatPeriod(1.0 / 500.0, 1.0 / 500.2), kTickJitter);
  }
}

TEST(Clock, SummedPeriodTwoSignalsRepeatAtTwiceTheTickBeat) {
  // Two k2 = 0 devices on the alpha = 3.1 2-cycle, 1 ms pulses, clocks 500 and 500.2 Hz; a
  // receiver sums g (s1 + s2) at 10 points per step. The in-phase negative peak
  // g (low + low) only occurs when both pulses overlap with the same phase; those windows
  // recur every 2 T1 T2 / |T2 - T1| = 10 s.
  ClockedNetworkSpec spec;
  const double low = -0.11940, g = 0.1;
  for (double f : {500.0, 500.2}) {
    ClockedDeviceSpec d;
    d.clock.period = 1.0 / f;
    d.clock.pulse_duration = 1e-3;
    d.x0 = 0.08714;
    spec.devices.push_back(d);
  }
  ClockedDeviceSpec rx;
  rx.role = DeviceRole::kReceiver;
  spec.devices.push_back(rx);
  spec.gains = Eigen::Matrix3d::Zero();
  spec.gains(2, 0) = spec.gains(2, 1) = g;
  ClockedNetwork net(spec);
  const double dt = 0.2e-3;
  // In-phase overlap windows are centred on 0, 10, 20, ... s and ~5 s wide (the tick offset
  // moves |T1 - T2| / T1 = 0.4 ms/s; pulses overlap while |offset| < 1 ms). Keep the complete
  // ones.
  const double t_end = 56.0;
  const std::vector<double> s = net.SampleReceived(2, t_end, dt);
  std::vector<double> centres;
  double start = -1, last = -1;
  auto close = [&] {
    if (start > 0.1 && last < t_end - 0.1) centres.push_back(0.5 * (start + last));
  };
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    if (s[i] < 0.98 * 2 * g * low) {
      if (start < 0 || t - last > 1.0) {
        if (start >= 0) close();
        start = t;
      }
      last = t;
    }
  }
  if (start >= 0) close();
  ASSERT_EQ(centres.size(), 5u);  // 10, 20, 30, 40, 50 (0 is cut by the start)
  // Sampling every dt quantises the offset at a window edge by dt, i.e. each edge time by
  // dt T1 / |T1 - T2| = 0.5 s at most, a centre by 0.5 s and the mean spacing over 4 intervals
  // by 2 * 0.5 / 4 = 0.25 s. The wrong candidate T1 T2 / |T2 - T1| = 5 s is far outside.
  const double kMeanTol = 2 * 0.5 / 4;
  const double mean = (centres.back() - centres.front()) / 4.0;
  EXPECT_NEAR(mean, PeriodTwoBeatPeriod(1.0 / 500.0, 1.0 / 500.2), kMeanTol);
}

}  // namespace
}  // namespace shoal::osc
