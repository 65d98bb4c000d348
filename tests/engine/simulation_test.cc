// The coupled loop end to end on small 2D scenes.
#include "engine/simulation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "engine/run_output.h"
#include "engine/run_summary.h"
#include "engine/scene_loader.h"
#include "field/field_solver.h"
#include "field/grid.h"

namespace shoal::engine {
namespace {

// Two devices 12 cm apart in a small 2D tank; `extra` is appended to the scene.
std::string TwoDeviceScene(const std::string& extra, const std::string& osc = "k2 = 0.3") {
  return R"(
[simulation]
duration = 0.3
dt = 0.01
seed = 11

[tank]
size = [0.4, 0.2, 0.1]

[field]
dimension = 2
cell_size = 0.01

[[device]]
name = "D1"
position = [-0.06, 0.0, 0.0]
emitter = { plus = [0.03, 0.01, 0.0], minus = [-0.03, 0.01, 0.0] }
receiver = { plus = [0.03, -0.01, 0.0], minus = [-0.03, -0.01, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, )" + osc + R"( }

[[device]]
name = "D2"
position = [0.06, 0.0, 0.0]
emitter = { plus = [0.03, 0.01, 0.0], minus = [-0.03, 0.01, 0.0] }
receiver = { plus = [0.03, -0.01, 0.0], minus = [-0.03, -0.01, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, )" + osc + R"( }
clock = { start_phase = 0.4, frequency_offset = 0.2 }
)" + extra;
}

RunResult RunText(const std::string& text, RunOptions options = {}) {
  const SceneSpec scene = ParseScene(text, "test.toml");
  Simulation sim(scene, options);
  sim.Run(nullptr);
  return sim.result();
}

TEST(Simulation, DeviceSwitchedOnByEventStartsTickingAtThatTime) {
  const RunResult r = RunText(TwoDeviceScene(R"(
[[event]]
time = 0.1
action = "device_off"
target = "D1"

[[event]]
time = 0.153
action = "device_on"
target = "D1"
)"));
  ASSERT_EQ(r.status, RunStatus::kComplete) << r.message;
  const DeviceRecord& d1 = r.devices[0];
  bool gap_seen = false;
  for (size_t k = 1; k < d1.tick_time.size(); ++k) {
    if (d1.tick_time[k] - d1.tick_time[k - 1] > 0.01) {
      gap_seen = true;
      EXPECT_LT(d1.tick_time[k - 1], 0.1);            // last tick before the switch-off
      EXPECT_GE(d1.tick_time[k - 1], 0.1 - 0.002);
      EXPECT_NEAR(d1.tick_time[k], 0.153, 1e-12);      // start_phase 0: first tick at switch-on
      EXPECT_EQ(d1.x[k], 0.1);                        // restarts from x0
    }
  }
  EXPECT_TRUE(gap_seen);
  EXPECT_EQ(d1.calibrations, 2);  // k1 auto: self-calibrates at every switch-on
}

TEST(Simulation, SelfCalibratedK1CancelsTheOwnSignalOfALoneDevice) {
  // D2 silent: D1's compensated term xi^w - k1 xi^o is down to noise and quantisation.
  const RunResult r = RunText(TwoDeviceScene("", "k2 = 0.5") + R"(
[[event]]
time = 0.0
action = "device_off"
target = "D2"
)");
  ASSERT_EQ(r.status, RunStatus::kComplete) << r.message;
  const DeviceRecord& d = r.devices[0];
  double worst = 0, own = 0;
  for (size_t k = d.x.size() / 2; k < d.x.size(); ++k) {
    const double k1 = d.emitted[k] >= 0 ? d.k1_positive : d.k1_negative;
    worst = std::max(worst, std::abs(d.received[k] - k1 * d.emitted[k]));
    own = std::max(own, std::abs(d.received[k]));
  }
  // Paper Part 2 (fig:coeffk10): with the calibrated k1 the self-signal is compensated "up to
  // the level of noise", the term's maximum amplitude being about 5e-3. What remains here is
  // noise, the -7 mV offset and the high-pass memory of the previous step.
  constexpr double kPaperResidual = 5e-3;
  EXPECT_LT(worst, kPaperResidual);
  EXPECT_GT(own, 10 * worst) << "own " << own << " residual " << worst;  // far above that
}

TEST(Simulation, TracesAndSummaryAreBitwiseIdenticalForOneAndTwoThreads) {
  const std::string text = TwoDeviceScene(R"(
[[auv]]
name = "mover"
shape = { kind = "sphere", radius = 0.02 }
position = [0.0, 0.06, 0.0]
motion = { kind = "constant_velocity", velocity = [0.05, 0.0, 0.0] }
)");
  const SceneSpec scene = ParseScene(text, "test.toml");
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Simulation sim(scene, {});
    sim.Run(nullptr);
    RunResult r = sim.result();
    r.times = StageTimes{};  // wall times differ between runs
    return std::make_pair(TracesCsv(scene, r), SummaryJson(scene, {}, r, Summarise(r)));
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(2);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
  EXPECT_GT(one.first.size(), 1000u);
}

TEST(Simulation, MovingBodyTriggersReSolvesAndStaticSceneSolvesTwice) {
  const RunResult still = RunText(TwoDeviceScene(""));
  EXPECT_EQ(still.field.resolves, 2);  // t = 0 and the end
  const RunResult moving = RunText(TwoDeviceScene(R"(
[[auv]]
name = "mover"
shape = { kind = "sphere", radius = 0.02 }
position = [0.0, 0.06, 0.0]
motion = { kind = "constant_velocity", velocity = [0.04, 0.0, 0.0] }
)"));
  // 4 cm/s, dt = 10 ms: 0.4 mm per step; resolve_distance 1 mm is first exceeded after 3 steps
  // (1.2 mm), so 30 steps give 10 solves after the one at t = 0 (the last one is the end).
  EXPECT_EQ(moving.field.resolves, 11);
}

TEST(Simulation, OscillatorDivergenceFailsTheRunWithExitCodeThree) {
  const RunResult r = RunText(TwoDeviceScene("", "k2 = 4.5, k1 = 0.0, divergence_limit = 1.0"));
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.message, testing::HasSubstr("diverged"));
  EXPECT_FALSE(r.devices[0].x.empty());  // what was recorded is kept
}

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `scene` into `dir` as `shoal run` does: rows streamed, data committed, then the summary.
RunResult RunIntoFolder(const SceneSpec& scene, const std::filesystem::path& dir,
                        const RunOptions& options = {}) {
  RunFolder folder(dir, scene);
  SimulationOptions so;
  so.keep_rows = false;
  Simulation sim(scene, options, so);
  sim.AddSink(&folder);
  sim.Run(nullptr);
  RunResult r = sim.result();
  folder.CommitData();
  folder.WriteSummary(options, r, {});
  if (r.status == RunStatus::kComplete) folder.MarkComplete();
  return r;
}

TEST(Simulation, FailedRunLeavesFolderMarkedIncomplete) {
  const SceneSpec scene =
      ParseScene(TwoDeviceScene("", "k2 = 4.5, k1 = 0.0, divergence_limit = 1.0"), "test.toml");
  const auto dir = std::filesystem::temp_directory_path() / "shoal_engine_test_failed";
  std::filesystem::remove_all(dir);
  RunIntoFolder(scene, dir);
  EXPECT_TRUE(std::filesystem::exists(dir / kIncompleteMarker));
  const std::string summary = ReadFile(dir / "summary.json");
  EXPECT_THAT(summary, testing::HasSubstr("\"status\": \"incomplete\""));
  EXPECT_THAT(summary, testing::HasSubstr("\"end\": \"failed\""));
  EXPECT_THAT(ReadFile(dir / "traces.csv"), testing::StartsWith("time,device,x,emitted"));
}

TEST(Simulation, InterruptedRunStopsAndIsMarkedIncomplete) {
  const SceneSpec scene = ParseScene(TwoDeviceScene(""), "test.toml");
  const auto dir = std::filesystem::temp_directory_path() / "shoal_engine_test_interrupted";
  std::filesystem::remove_all(dir);
  std::atomic<bool> stop{true};  // as if SIGINT arrived before the first step
  RunOptions o;
  o.stop_requested = &stop;
  const RunResult r = RunIntoFolder(scene, dir, o);
  EXPECT_EQ(r.status, RunStatus::kInterrupted);
  EXPECT_LT(r.sim_time, scene.simulation.duration);
  EXPECT_TRUE(std::filesystem::exists(dir / kIncompleteMarker));
  EXPECT_THAT(ReadFile(dir / "summary.json"), testing::HasSubstr("\"end\": \"interrupted\""));
}

TEST(Simulation, CompleteRunRemovesTheMarker) {
  const SceneSpec scene = ParseScene(TwoDeviceScene(""), "test.toml");
  const auto dir = std::filesystem::temp_directory_path() / "shoal_engine_test_complete";
  std::filesystem::remove_all(dir);
  RunIntoFolder(scene, dir);
  EXPECT_FALSE(std::filesystem::exists(dir / kIncompleteMarker));
  EXPECT_THAT(ReadFile(dir / "summary.json"), testing::HasSubstr("\"status\": \"complete\""));
  EXPECT_TRUE(std::filesystem::exists(dir / "scene.resolved.toml"));
}

// `text` with `keys` added to its [field] table.
std::string WithCoupling(std::string text, const std::string& keys) {
  const std::string header = "[field]\n";
  const size_t pos = text.find(header);
  EXPECT_NE(pos, std::string::npos);
  text.insert(pos + header.size(), keys);
  return text;
}

// The largest |a - b| over the received values of device `i`, and the largest |b|.
std::pair<double, double> ReceivedDifference(const RunResult& a, const RunResult& b, int i) {
  EXPECT_EQ(a.devices[i].received.size(), b.devices[i].received.size());
  double worst = 0, scale = 0;
  for (size_t k = 0; k < std::min(a.devices[i].received.size(), b.devices[i].received.size());
       ++k) {
    worst = std::max(worst, std::abs(a.devices[i].received[k] - b.devices[i].received[k]));
    scale = std::max(scale, std::abs(b.devices[i].received[k]));
  }
  return {worst, scale};
}

TEST(Simulation, PerDipoleCouplingOfTwoDevicesEqualsTheMatrixForEitherReduction) {
  // With one receiver besides the emitter itself, g^j = g_ij for both reductions (mean of one
  // value, largest of one value), so eq:coupl121 is the full matrix coupling.
  const std::string text = TwoDeviceScene("");
  const RunResult matrix = RunText(WithCoupling(text, "coupling = \"matrix\"\n"));
  ASSERT_EQ(matrix.status, RunStatus::kComplete) << matrix.message;
  for (const char* reduction : {"mean", "max"}) {
    const RunResult per_dipole = RunText(WithCoupling(
        text, std::string("coupling = \"per-dipole\"\nreduction = \"") + reduction + "\"\n"));
    ASSERT_EQ(per_dipole.status, RunStatus::kComplete) << per_dipole.message;
    for (int i = 0; i < 2; ++i) {
      const auto [worst, scale] = ReceivedDifference(per_dipole, matrix, i);
      constexpr double kRoundOff = 1e-12;  // same sums, same order: round-off only
      EXPECT_LE(worst, kRoundOff * scale) << reduction << " device " << i;
      EXPECT_GT(scale, 0.0);
    }
  }
}

TEST(Simulation, MatrixCouplingKeyChangesTheReceivedSignal) {
  // Guards the key being read at all: the default hardware chain (high-pass, noise, offset,
  // ADC) reads differently from the ideal matrix coupling.
  const std::string text = TwoDeviceScene("");
  const RunResult hw = RunText(text);
  const RunResult matrix = RunText(WithCoupling(text, "coupling = \"matrix\"\n"));
  ASSERT_EQ(hw.status, RunStatus::kComplete) << hw.message;
  ASSERT_EQ(matrix.status, RunStatus::kComplete) << matrix.message;
  const auto [worst, scale] = ReceivedDifference(hw, matrix, 1);
  EXPECT_GT(worst, 1e-3 * scale);
}

TEST(Simulation, K1OffsetActsExactlyAsAShiftOfAGivenK1) {
  // k1 = 0.25 with k1_offset = 0.125 runs bitwise like k1 = 0.375 (binary-exact sums), and
  // unlike k1 = 0.25 (so the comparison can fail).
  const RunResult shifted = RunText(TwoDeviceScene("", "k2 = 0.3, k1 = 0.25, k1_offset = 0.125"));
  const RunResult direct = RunText(TwoDeviceScene("", "k2 = 0.3, k1 = 0.375"));
  const RunResult plain = RunText(TwoDeviceScene("", "k2 = 0.3, k1 = 0.25"));
  ASSERT_EQ(shifted.status, RunStatus::kComplete) << shifted.message;
  ASSERT_EQ(direct.status, RunStatus::kComplete) << direct.message;
  ASSERT_EQ(plain.status, RunStatus::kComplete) << plain.message;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(shifted.devices[i].x, direct.devices[i].x) << "device " << i;
    EXPECT_EQ(shifted.devices[i].k1_positive, 0.375);
    EXPECT_NE(shifted.devices[i].x, plain.devices[i].x) << "device " << i;
  }
}

TEST(Simulation, K1OffsetIsAddedToTheSelfCalibratedK1) {
  // Self-calibration does not depend on the offset (same seed, same geometry); the k1 in use
  // is the calibrated one plus the offset, for each sign.
  constexpr double kOffset = 0.01;
  const RunResult base = RunText(TwoDeviceScene("", "k2 = 0.3"));
  const RunResult shifted = RunText(TwoDeviceScene("", "k2 = 0.3, k1_offset = 0.01"));
  ASSERT_EQ(base.status, RunStatus::kComplete) << base.message;
  ASSERT_EQ(shifted.status, RunStatus::kComplete) << shifted.message;
  constexpr double kRoundOff = 1e-14;  // one addition: a few ulp of a k1 of order 1
  for (int i = 0; i < 2; ++i) {
    ASSERT_GT(base.devices[i].calibrations, 0) << "device " << i;
    EXPECT_NEAR(shifted.devices[i].k1_positive - base.devices[i].k1_positive, kOffset, kRoundOff);
    EXPECT_NEAR(shifted.devices[i].k1_negative - base.devices[i].k1_negative, kOffset, kRoundOff);
  }
}

TEST(Simulation, IdealMatrixCouplingMatchesTheSmallSignalGainOfTheChain) {
  // Without filter, noise, offset and ADC, and with a symmetric amplifier, the hardware chain
  // is linear: its reading equals the matrix coupling's sum_j g_ij xi^o_j.
  const std::string hw =
      "hardware = { highpass_cutoff = 0.0, noise_rms = 0.0, offset = 0.0, adc_bits = 0 }\n";
  std::string text = TwoDeviceScene("", "k2 = 0.0");
  // Insert the same hardware table into both devices.
  for (size_t pos = 0; (pos = text.find("oscillator = {", pos)) != std::string::npos;) {
    text.insert(pos, hw);
    pos += hw.size() + 14;
  }
  const RunResult a = RunText(text), b = RunText(WithCoupling(text, "coupling = \"matrix\"\n"));
  ASSERT_EQ(a.status, RunStatus::kComplete) << a.message;
  ASSERT_EQ(b.status, RunStatus::kComplete) << b.message;
  ASSERT_EQ(a.devices[1].received.size(), b.devices[1].received.size());
  double worst = 0, scale = 0;
  for (size_t k = 0; k < a.devices[1].received.size(); ++k) {
    worst = std::max(worst, std::abs(a.devices[1].received[k] - b.devices[1].received[k]));
    scale = std::max(scale, std::abs(b.devices[1].received[k]));
  }
  EXPECT_LT(worst, 1e-9 * scale);
  EXPECT_GT(scale, 0.0);
}

TEST(Simulation, RemovingABodySwitchesOffTheDevicesItCarries) {
  std::string text = TwoDeviceScene(R"(
[[auv]]
name = "carrier"
shape = { kind = "sphere", radius = 0.005 }
position = [-0.06, 0.0, 0.0]

[[event]]
time = 0.1
action = "remove_body"
target = "carrier"
)");
  text.replace(text.find("position = [-0.06, 0.0, 0.0]\nemitter"), 28, "body = \"carrier\"");
  const RunResult r = RunText(text);
  ASSERT_EQ(r.status, RunStatus::kComplete) << r.message;
  const DeviceRecord& d1 = r.devices[0];
  ASSERT_FALSE(d1.tick_time.empty());
  EXPECT_LT(d1.tick_time.back(), 0.1);          // nothing after the removal
  EXPECT_GE(d1.tick_time.back(), 0.1 - 0.002);  // ticking until then (2 ms clock)
  EXPECT_GT(r.devices[1].tick_time.back(), 0.29);  // D2 carries on
}

TEST(Simulation, CurrentModeImpedanceFollowsTheMultiPortResistances) {
  const std::string text = R"(
[simulation]
duration = 0.1
dt = 0.01

[tank]
size = [0.4, 0.2, 0.1]

[field]
dimension = 2
cell_size = 0.01

[[device]]
name = "C1"
mode = "current"
emitter = { plus = [-0.08, 0.0, 0.0], minus = [-0.02, 0.0, 0.0] }
current = { frequency = 100.0, amplitude = 1.0, rms_window = 0.05, sample_rate = 20000.0 }

[[device]]
name = "C2"
mode = "current"
emitter = { plus = [0.03, 0.02, 0.0], minus = [0.09, 0.02, 0.0] }
current = { frequency = 140.0, amplitude = 0.5, rms_window = 0.05, sample_rate = 20000.0 }
)";
  const RunResult r = RunText(text);
  ASSERT_EQ(r.status, RunStatus::kComplete) << r.message;
  // Independent solve of the two ports: R with the self-resistances (contact included) on the
  // diagonal; I = R^-1 V. Over whole periods of both drives (5 and 7 periods in 50 ms, 1000
  // samples) the discrete RMS of I1 = Y11 V1 + Y12 V2 is sqrt((Y11 A1)^2 + (Y12 A2)^2) / sqrt 2.
  field::FieldSpec spec;
  spec.grid = field::MakeTankGrid(Eigen::Vector3d(-0.2, -0.1, -0.05), Eigen::Vector3d(0.4, 0.2, 0.1),
                                  0.01, true);
  spec.water_conductivity = 0.05;
  field::FieldSolver solver(spec);
  solver.Update({});
  auto pair = [](Eigen::Vector3d a, Eigen::Vector3d b) {
    field::ElectrodePair p;
    p.plus.p_W = a;
    p.minus.p_W = b;
    p.plus.radius = p.minus.radius = 0.002;                          // scene default
    p.plus.contact_resistance = p.minus.contact_resistance = 100.0;  // scene default
    return p;
  };
  const auto c1 = pair({-0.08, 0, 0}, {-0.02, 0, 0}), c2 = pair({0.03, 0.02, 0}, {0.09, 0.02, 0});
  const field::TransferResult t = solver.SolveTransfer({c1, c2}, {c1, c2});
  Eigen::Matrix2d rm = t.R;
  rm(0, 0) = t.self_R[0];
  rm(1, 1) = t.self_R[1];
  rm = 0.5 * (rm + rm.transpose()).eval();
  const Eigen::Matrix2d y = rm.inverse();
  const double z1 = 1.0 / std::hypot(y(0, 0) * 1.0, y(0, 1) * 0.5);
  const double z2 = 0.5 / std::hypot(y(1, 0) * 1.0, y(1, 1) * 0.5);
  ASSERT_EQ(r.devices[0].impedance.size(), 2u);
  constexpr double kTol = 1e-9;  // discrete sums of whole periods are exact up to round-off
  for (double z : r.devices[0].impedance) EXPECT_NEAR(z, z1, kTol * z1);
  for (double z : r.devices[1].impedance) EXPECT_NEAR(z, z2, kTol * z2);
  // The neighbour matters: without it C1 would show its bare self-resistance.
  EXPECT_GT(std::abs(z1 - t.self_R[0]), 1e-6 * z1);
}

TEST(Simulation, SummaryReportsPeriodTwoAndTheUncoupledRatio) {
  // k2 = 0: the devices ignore the water, so x follows the bare map, whose 2-cycle at
  // alpha = 3.1 is x = y - (a - 1)/a with y the logistic 2-cycle (a + 1 -+ sqrt((a+1)(a-3)))/2a.
  const RunResult r = RunText(TwoDeviceScene("", "k2 = 0.0"));
  ASSERT_EQ(r.status, RunStatus::kComplete) << r.message;
  const RunSummary s = Summarise(r);
  const double a = 3.1, disc = std::sqrt((a + 1) * (a - 3));
  const double x_hi = (a + 1 + disc) / (2 * a) - (a - 1) / a;
  const double x_lo = (a + 1 - disc) / (2 * a) - (a - 1) / a;
  ASSERT_TRUE(s.devices[0].period.has_value());
  EXPECT_EQ(*s.devices[0].period, 2);
  ASSERT_TRUE(s.devices[0].ratio.has_value());
  EXPECT_NEAR(*s.devices[0].ratio, x_hi / x_lo, 1e-9);  // converged within 150 ticks
  EXPECT_NEAR(s.devices[0].x_max, x_hi, 1e-9);
  EXPECT_EQ(s.devices[0].mirror_verdict, "period-2");
  // Both devices run the same bare orbit from the same x0 (on different clocks): aligned by
  // tick index they agree from the first tick, one cluster.
  EXPECT_TRUE(s.sync.synchronised);
  EXPECT_EQ(s.sync.clusters, 1);
}

}  // namespace
}  // namespace shoal::engine
