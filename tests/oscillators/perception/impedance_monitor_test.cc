// The current-mode impedance monitor (oscillators/perception/impedance_monitor.h) on a port
// whose current is written out here: i = v / R + y_01 v_1 + noise.
#include "oscillators/perception/impedance_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/random.h"

namespace shoal::osc::perception {
namespace {

constexpr double kRate = 20000.0;  // samples/s
constexpr int kWindow = 1000;      // 50 ms: 5 cycles at 100 Hz, 7.5 at 150 Hz

struct Port {
  double r = 5000.0;    // own resistance [ohm]
  double y01 = 0.0;     // admittance from the other dipole [S]
  double f1 = 150.0;    // its frequency [Hz]
  double noise = 2e-7;  // [A] rms (1e-3 of the 2e-4 A own current)
};

// Feeds `windows` windows from sample index n0; returns the state after.
void Feed(const ImpedanceMonitorSpec& spec,
          ImpedanceMonitorState& st,
          const Port& p,
          int64_t n0,
          int windows,
          Rng& rng) {
  for (int64_t n = n0; n < n0 + int64_t{windows} * kWindow; ++n) {
    const double t = n / kRate;
    const double v = std::sin(2 * M_PI * 100.0 * t);
    const double i = v / p.r + p.y01 * std::sin(2 * M_PI * p.f1 * t + 0.4) + p.noise * rng.Normal();
    StepImpedanceMonitor(spec, st, t, v, i);
  }
}

ImpedanceMonitorSpec Spec() {
  ImpedanceMonitorSpec s;
  s.frequency = 100.0;
  s.samples_per_window = kWindow;
  return s;
}

TEST(ImpedanceMonitor, WindowQuantitiesAreTheClosedForms) {
  ImpedanceMonitorState st;
  Port p;
  p.noise = 0.0;
  p.y01 = 4e-6;  // 2% of the own current amplitude 2e-4 A
  p.f1 = 160.0;  // 8 cycles per window: orthogonal to the own 5 cycles over the window
  Rng rng(1);
  Feed(Spec(), st, p, 0, 1, rng);
  ASSERT_TRUE(st.window_ready);
  // Sampled sines of whole cycles are orthogonal to rounding (~1e-13 relative per sum).
  constexpr double kTol = 1e-9;
  EXPECT_NEAR(st.z_own, 5000.0, 5000.0 * kTol);
  const double ratio = 4e-6 / 2e-4;
  EXPECT_NEAR(st.q, ratio / std::sqrt(1 + ratio * ratio), kTol);
  // V_rms / I_rms with I_rms^2 = (2e-4^2 + 4e-6^2) / 2.
  EXPECT_NEAR(st.z_rms, 5000.0 / std::sqrt(1 + ratio * ratio), 5000.0 * kTol);
}

TEST(ImpedanceMonitor, ResistanceStepIsAnObject) {
  ImpedanceMonitorState st;
  Port p;
  Rng rng(2);
  Feed(Spec(), st, p, 0, 25, rng);  // 20 training windows, 5 armed
  ASSERT_TRUE(st.trained);
  ASSERT_EQ(st.alarms, 0);
  p.r *= 1.005;  // an insulating object near the dipole: +0.5%
  Feed(Spec(), st, p, 25 * kWindow, 2, rng);
  ASSERT_EQ(st.alarms, 1);
  EXPECT_EQ(st.last_event, ImpedanceEvent::kObject);
  EXPECT_NEAR(st.last_change, 0.005, 1e-3);
}

TEST(ImpedanceMonitor, ADipoleAtAnotherFrequencyIsADipole) {
  ImpedanceMonitorState st;
  Port p;
  Rng rng(3);
  Feed(Spec(), st, p, 0, 25, rng);
  p.y01 = 2e-6;  // 1% of the own current: |dZ_own| stays ~0
  Feed(Spec(), st, p, 25 * kWindow, 2, rng);
  ASSERT_EQ(st.alarms, 1);
  EXPECT_EQ(st.last_event, ImpedanceEvent::kDipole);
  EXPECT_TRUE(st.last_interference);
}

TEST(ImpedanceMonitor, StaticPortGivesNoAlarm) {
  // Designed 1e4 windows between false alarms per test; 2000 windows -> 0.4 expected.
  ImpedanceMonitorState st;
  Port p;
  Rng rng(4);
  Feed(Spec(), st, p, 0, 2000, rng);
  EXPECT_LE(st.alarms, 2);
}

TEST(ImpedanceMonitor, BadSettingsAreRejected) {
  ImpedanceMonitorSpec s = Spec();
  s.samples_per_window = 2;
  EXPECT_THROW(s.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::osc::perception
