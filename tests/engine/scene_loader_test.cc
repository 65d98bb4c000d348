// The scene loader: every error class names file:line:col and the fix; defaults are the
// documented (paper) values; load -> write resolved -> load gives the same spec.
//
// Line:column expectations are counted by hand from the scene text in each test (1-based;
// the column is where the offending value or key starts).

#include "engine/scene_loader.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/scene_writer.h"

namespace shoal::engine {
namespace {

using ::testing::HasSubstr;

// The message of the InputError that parsing `text` throws, or "" when it parses.
std::string ErrorOf(const std::string& text) {
  try {
    ParseScene(text, "bad.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A valid 2D scene with one emitting and one listening device; tests append to it.
const char* kBase = R"([simulation]
duration = 0.1

[field]
dimension = 2

[[device]]
name = "TX"
position = [-0.1, 0.0, 0.0]
receive = false
emitter = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }

[[device]]
name = "RX"
position = [0.1, 0.0, 0.0]
emit = false
receiver = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
)";

TEST(SceneLoader, BaseSceneIsValid) { EXPECT_EQ(ErrorOf(kBase), ""); }

// ---- Syntax --------------------------------------------------------------------------------

TEST(SceneLoader, SyntaxErrorCitesLineAndColumn) {
  // Line 2, column 12 is the second '=' (`duration = = 1.0`).
  const std::string e = ErrorOf("[simulation]\nduration = = 1.0\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:12:"));
  EXPECT_THAT(e, HasSubstr("TOML syntax error"));
}

TEST(SceneLoader, RedefinedTableIsASyntaxErrorAtItsHeader) {
  const std::string e = ErrorOf("[tank]\nsize = [1.0, 1.0, 1.0]\n[tank]\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:3:1:"));
}

TEST(SceneLoader, UnreadableFileNamesThePath) {
  try {
    LoadScene("no/such/scene.toml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no/such/scene.toml: cannot open"));
  }
}

// ---- Unknown keys --------------------------------------------------------------------------

TEST(SceneLoader, UnknownKeySuggestsTheClosestKnownKey) {
  const std::string e = ErrorOf("[simulation]\n  durration = 1.0\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:3:"));
  EXPECT_THAT(e, HasSubstr("unknown key 'durration' in [simulation]"));
  EXPECT_THAT(e, HasSubstr("did you mean 'duration'?"));
}

TEST(SceneLoader, UnknownKeyInADeviceSubTableSuggestsWithinThatTable) {
  const std::string text = std::string(kBase) + "oscillator = { alpah = 3.0 }\n";
  // The appended line is line 18; `alpah` starts at column 16.
  const std::string e = ErrorOf(text);
  EXPECT_THAT(e, HasSubstr("bad.toml:18:16:"));
  EXPECT_THAT(e, HasSubstr("device 'RX'.oscillator"));
  EXPECT_THAT(e, HasSubstr("did you mean 'alpha'?"));
}

TEST(SceneLoader, MisspelledSectionIsReportedBeforeAnythingIsDefaulted) {
  const std::string e = ErrorOf("[simulaton]\nduration = 1.0\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:1:2:"));
  EXPECT_THAT(e, HasSubstr("did you mean 'simulation'?"));
}

TEST(SceneLoader, SweepSectionIsNotYetAKnownSection) {
  const std::string e = ErrorOf("[sweep]\nparameter = \"k2\"\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:1:2:"));
  EXPECT_THAT(e, HasSubstr("unknown key 'sweep' in the top level."));
}

TEST(SceneLoader, KeyThatBelongsToAnotherShapeKindIsUnknown) {
  const std::string e = ErrorOf(
      "[[obstacle]]\nname = \"s\"\nshape = { kind = \"sphere\", radius = 0.02, size = [1, 1, "
      "1] }\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:3:"));
  EXPECT_THAT(e, HasSubstr("unknown key 'size'"));
  EXPECT_THAT(e, HasSubstr("Known keys: kind, radius."));
}

// ---- Types ---------------------------------------------------------------------------------

TEST(SceneLoader, WrongTypeSaysWhatWasExpectedAndWhatCame) {
  const std::string e = ErrorOf("[simulation]\nduration = \"long\"\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:12:"));
  EXPECT_THAT(e, HasSubstr("simulation.duration: expected a number, got a string (\"long\")"));
}

TEST(SceneLoader, FloatWhereAnIntegerIsNeededIsRejected) {
  const std::string e = ErrorOf("[field]\nresolve_every = 2.5\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:17:"));
  EXPECT_THAT(e, HasSubstr("expected an integer, got a floating-point number (2.5)"));
}

TEST(SceneLoader, VectorWithTheWrongLengthIsRejected) {
  const std::string e = ErrorOf("[tank]\nsize = [0.6, 0.3]\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:8:"));
  EXPECT_THAT(e, HasSubstr("expected 3 numbers [x, y, z], got 2"));
}

TEST(SceneLoader, UnknownEnumNameSuggestsTheClosestName) {
  const std::string e = ErrorOf("[field]\nsolver = \"cholmd\"\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:10:"));
  EXPECT_THAT(e, HasSubstr("did you mean \"cholmod\"?"));
  EXPECT_THAT(e, HasSubstr("Allowed: \"auto\", \"cholmod\", \"pfmg\", \"multigrid\"."));
}

TEST(SceneLoader, CalibrationIsOffByDefaultAndNamesItsChoices) {
  EXPECT_EQ(ParseScene(kBase, "base.toml").field.calibration, FieldCalibration::kNone);
  const std::string e = ErrorOf("[field]\ncalibration = \"homogeneous\"\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:15:"));
  EXPECT_THAT(e, HasSubstr("Allowed: \"none\", \"homogeneous-tank\"."));
}

TEST(SceneLoader, CouplingDefaultsToTheHardwareChainAndMeanReduction) {
  const SceneSpec s = ParseScene(kBase, "base.toml");
  EXPECT_EQ(s.field.coupling, CouplingModel::kHardware);
  EXPECT_EQ(s.field.reduction, PerDipoleReduction::kMeanOverReceivers);
}

TEST(SceneLoader, PerDipoleCouplingAndReductionAreReadFromTheFieldTable) {
  const SceneSpec s =
      ParseScene("[field]\ncoupling = \"per-dipole\"\nreduction = \"max\"\n", "f.toml");
  EXPECT_EQ(s.field.coupling, CouplingModel::kPerDipole);
  EXPECT_EQ(s.field.reduction, PerDipoleReduction::kMaxOverReceivers);
}

TEST(SceneLoader, UnknownCouplingModelSuggestsTheClosestName) {
  const std::string e = ErrorOf("[field]\ncoupling = \"per_dipole\"\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:12:"));
  EXPECT_THAT(e, HasSubstr("did you mean \"per-dipole\"?"));
  EXPECT_THAT(e, HasSubstr("Allowed: \"hardware\", \"matrix\", \"per-dipole\"."));
}

TEST(SceneLoader, UnknownReductionSuggestsTheClosestName) {
  const std::string e = ErrorOf("[field]\ncoupling = \"per-dipole\"\nreduction = \"maen\"\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:3:13:"));
  EXPECT_THAT(e, HasSubstr("did you mean \"mean\"?"));
  EXPECT_THAT(e, HasSubstr("Allowed: \"mean\", \"max\"."));
}

TEST(SceneLoader, ReductionWithoutPerDipoleCouplingIsRejectedAtTheReductionKey) {
  const std::string e = ErrorOf("[field]\ncoupling = \"matrix\"\nreduction = \"max\"\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:3:13:"));
  EXPECT_THAT(e, HasSubstr("reduction applies to coupling = \"per-dipole\" only"));
}

// ---- Ranges --------------------------------------------------------------------------------

TEST(SceneLoader, OutOfRangeNamesValueUnitAndAllowedRange) {
  const std::string e = ErrorOf("[tank]\nwater_conductivity = 7\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:22:"));
  EXPECT_THAT(e, HasSubstr("tank.water_conductivity: value 7 S/m is out of range; allowed: "
                           "0.005 S/m to 5 S/m"));
}

TEST(SceneLoader, OpenBoundIsDescribedAsStrict) {
  const std::string e = ErrorOf("[simulation]\nduration = 0.0\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:2:12:"));
  EXPECT_THAT(e, HasSubstr("allowed: > 0 s and <= 3600 s"));
}

TEST(SceneLoader, KDacMustKeepCodesInsideTheDacRange) {
  // 12 bits: |x| k_dac < 2048 needs k_dac < 2^11 for |x| up to 1.
  const std::string text = std::string(kBase) + "hardware = { k_dac = 4096.0 }\n";
  const std::string e = ErrorOf(text);
  EXPECT_THAT(e, HasSubstr("bad.toml:18:22:"));
  EXPECT_THAT(e, HasSubstr("allowed: > 0 codes and < 2048 codes"));
}

TEST(SceneLoader, CurrentModeFrequencyOutsideThePaperBandIsRejected) {
  const std::string e = ErrorOf(R"([[device]]
name = "C"
mode = "current"
emitter = { plus = [0.02, 0.0, 0.0], minus = [-0.02, 0.0, 0.0] }
current = { frequency = 1000.0 }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:5:25:"));
  EXPECT_THAT(e, HasSubstr("allowed: 70 Hz to 450 Hz"));
}

// ---- Semantic checks -----------------------------------------------------------------------

TEST(SceneLoader, EmittingDeviceWithoutEmitterIsRejected) {
  const std::string e = ErrorOf(R"([[device]]
name = "D"
receiver = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:1:1:"));
  EXPECT_THAT(e, HasSubstr("the device emits but has no emitter"));
  EXPECT_THAT(e, HasSubstr("or set emit = false"));
}

TEST(SceneLoader, SceneWhereNoDeviceEmitsIsRejected) {
  const std::string e = ErrorOf(R"([[device]]
name = "RX"
emit = false
receiver = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:1:1:"));
  EXPECT_THAT(e, HasSubstr("no device emits"));
}

TEST(SceneLoader, AutoK1OnAListenOnlyDeviceIsRejected) {
  const std::string text = std::string(kBase) + "oscillator = { k1 = \"auto\" }\n";
  const std::string e = ErrorOf(text);
  EXPECT_THAT(e, HasSubstr("bad.toml:18:21:"));
  EXPECT_THAT(e, HasSubstr("does not emit; set k1 = 0"));
}

TEST(SceneLoader, DeviceOnAnUnknownBodySuggestsAnAuv) {
  const std::string e = ErrorOf(R"([[auv]]
name = "alpha"
shape = { kind = "sphere", radius = 0.02 }

[[device]]
name = "D"
body = "alpah"
emitter = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
receive = false
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:7:8:"));
  EXPECT_THAT(e, HasSubstr("no auv named 'alpah'; did you mean 'alpha'?"));
}

TEST(SceneLoader, DuplicateNamesCiteBothPlaces) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[obstacle]]
name = "TX"
shape = { kind = "sphere", radius = 0.02 }
position = [0.0, 0.1, 0.0]
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:8:8:"));  // the device, read after the obstacle
  EXPECT_THAT(e, HasSubstr("already used at bad.toml:20:8"));
}

TEST(SceneLoader, EventOnAnUnknownDeviceSuggestsTheClosestName) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[event]]
time = 0.05
action = "device_off"
target = "TY"
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:22:10:"));
  EXPECT_THAT(e, HasSubstr("no device named 'TY'; did you mean 'TX'?"));
}

TEST(SceneLoader, SetEventWithAnUnknownParameterListsTheSettableOnes) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[event]]
time = 0.05
action = "set"
target = "TX"
parameter = "oscillator.k22"
value = 0.1
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:23:13:"));
  EXPECT_THAT(e, HasSubstr("did you mean 'oscillator.k2'?"));
}

TEST(SceneLoader, SetEventValueIsCheckedAgainstTheParameterRange) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[event]]
time = 0.05
action = "set"
target = "tank"
parameter = "water_conductivity"
value = 9.0
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:24:9:"));
  EXPECT_THAT(e, HasSubstr("value 9 S/m is out of range; allowed: 0.005 S/m to 5 S/m"));
}

TEST(SceneLoader, EventAfterTheEndOfTheRunIsRejected) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[event]]
time = 0.5
action = "device_off"
target = "TX"
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:20:8:"));
  EXPECT_THAT(e, HasSubstr("allowed: 0 s to 0.1 s"));
}

TEST(SceneLoader, InsertingABodyAlreadyInTheWaterIsRejected) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[obstacle]]
name = "stone"
shape = { kind = "sphere", radius = 0.02 }
position = [0.0, 0.1, 0.0]

[[event]]
time = 0.05
action = "insert_body"
target = "stone"
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:26:10:"));
  EXPECT_THAT(e, HasSubstr("already in the water at t = 0.05 s; give it present = false"));
}

TEST(SceneLoader, WaypointTimesMustIncrease) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[obstacle]]
name = "stone"
shape = { kind = "sphere", radius = 0.02 }
position = [0.0, 0.1, 0.0]
motion = { kind = "waypoints", points = [[0.0, 0.1, 0.0], [0.1, 0.1, 0.0]], times = [0.5, 0.5] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:23:85:"));
  EXPECT_THAT(e, HasSubstr("times must increase strictly; times[1] = 0.5 s follows 0.5 s"));
}

TEST(SceneLoader, CirclingBodyMustStartOnItsCircle) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[obstacle]]
name = "stone"
shape = { kind = "sphere", radius = 0.02 }
position = [0.0, 0.1, 0.0]
motion = { kind = "circle", center = [0.0, 0.0, 0.0], radius = 0.05, period = 1.0 }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:22:12:"));
  EXPECT_THAT(e, HasSubstr("starts on its circle at [0.05, 0, 0] m"));
}

TEST(SceneLoader, GridWithTooFewCellsIsRejected) {
  const std::string e = ErrorOf("[tank]\nsize = [0.1, 0.1, 0.1]\n[field]\ncell_size = 0.05\n");
  EXPECT_THAT(e, HasSubstr("bad.toml:4:13:"));
  EXPECT_THAT(e, HasSubstr("gives 2 cells along x"));
}

// ---- Geometry (ValidateSceneGeometry through the loader) -----------------------------------

TEST(SceneLoader, OverlappingBodiesAreRejectedAtTheLaterBodysPosition) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[obstacle]]
name = "a"
shape = { kind = "sphere", radius = 0.03 }
position = [0.0, 0.1, 0.0]

[[obstacle]]
name = "b"
shape = { kind = "box", size = [0.04, 0.04, 0.04] }
position = [0.045, 0.1, 0.0]
)");
  // Box face at x = 0.025 lies inside the sphere (radius 0.03): they overlap.
  EXPECT_THAT(e, HasSubstr("bad.toml:27:12:"));
  EXPECT_THAT(e, HasSubstr("obstacle 'b' overlaps obstacle 'a' at t = 0"));
}

TEST(SceneLoader, BodiesThatOnlyComeCloseAreAccepted) {
  // Same as above with the box 2 mm further: face at x = 0.032 > 0.03.
  EXPECT_EQ(ErrorOf(std::string(kBase) + R"(
[[obstacle]]
name = "a"
shape = { kind = "sphere", radius = 0.03 }
position = [0.0, 0.1, 0.0]

[[obstacle]]
name = "b"
shape = { kind = "box", size = [0.04, 0.04, 0.04] }
position = [0.052, 0.1, 0.0]
)"),
            "");
}

TEST(SceneLoader, ElectrodeOutsideTheWaterIsRejected) {
  // Default tank x range is [-0.3, 0.3]; the plus electrode at x = 0.31 is outside.
  const std::string e = ErrorOf(R"([field]
dimension = 2

[[device]]
name = "TX"
position = [0.27, 0.0, 0.0]
receive = false
emitter = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:8:20:"));
  EXPECT_THAT(e, HasSubstr("emitter plus electrode at [0.31, 0, 0] m (world) is outside the "
                           "water"));
}

TEST(SceneLoader, ElectrodeInsideAnInsulatingHullIsRejected) {
  // The capsule's straight part spans x in [-0.05, 0.05] with radius 0.02: (0.03, 0, 0) is
  // inside.
  const std::string e = ErrorOf(R"([field]
dimension = 2

[[auv]]
name = "A"
shape = { kind = "capsule", radius = 0.02, length = 0.1 }

[[device]]
name = "TX"
body = "A"
receive = false
emitter = { plus = [0.03, 0.0, 0.0], minus = [-0.09, 0.0, 0.0] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:12:20:"));
  EXPECT_THAT(e, HasSubstr("lies inside insulating auv 'A'"));
}

TEST(SceneLoader, ElectrodeInsideAConductingBodyIsAccepted) {
  EXPECT_EQ(ErrorOf(R"([field]
dimension = 2

[[obstacle]]
name = "metal"
shape = { kind = "sphere", radius = 0.02 }
position = [0.0, 0.1, 0.0]
conductivity = 1e6

[[device]]
name = "TX"
position = [0.0, 0.1, 0.0]
receive = false
emitter = { plus = [0.01, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
)"),
            "");
}

TEST(SceneLoader, DipoleShorterThanTwoCellsIsRejected) {
  const std::string e = ErrorOf(R"([field]
dimension = 2
cell_size = 0.005

[[device]]
name = "TX"
receive = false
emitter = { plus = [0.004, 0.0, 0.0], minus = [-0.004, 0.0, 0.0] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:8:"));
  EXPECT_THAT(e, HasSubstr("under two grid cells"));
}

TEST(SceneLoader, TouchingElectrodesAreRejected) {
  const std::string e = ErrorOf(std::string(kBase) + R"(
[[device]]
name = "RX2"
position = [0.1, 0.003, 0.0]
emit = false
receiver = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:23:21:"));
  EXPECT_THAT(e, HasSubstr("device 'RX2' receiver plus electrode touches device 'RX' "
                           "receiver plus"));
}

// ---- Defaults ------------------------------------------------------------------------------

TEST(SceneLoader, DefaultsAreThePapersHardwareAndTheDocumentedValues) {
  const SceneSpec s = ParseScene(kBase, "base.toml");
  // docs/scene-format.md and the paper (Sec. III/IV): 2 ms steps, alpha = 3.1, x0 = 0.1,
  // 16 Hz high-pass, +-10 V input range, 12-bit DAC/ADC, +-5 V drive, bias -0.007 V.
  const DeviceSpec& rx = s.devices[1];
  EXPECT_EQ(rx.clock.period, 0.002);
  EXPECT_EQ(rx.clock.pulse_duration, 0.002);  // filled: one whole step
  EXPECT_EQ(rx.clock.read_delay, 1e-4);
  EXPECT_EQ(rx.oscillator.alpha, 3.1);
  EXPECT_EQ(rx.oscillator.x0, 0.1);
  EXPECT_EQ(rx.oscillator.k2, 0.0);
  EXPECT_EQ(rx.oscillator.k1, 0.0);  // listen-only: nothing to calibrate
  EXPECT_EQ(rx.hardware.highpass_cutoff, 16.0);
  EXPECT_EQ(rx.hardware.input_range, 10.0);
  EXPECT_EQ(rx.hardware.dac_bits, 12);
  EXPECT_EQ(rx.hardware.adc_bits, 12);
  EXPECT_EQ(rx.hardware.dac_voltage, 5.0);
  EXPECT_EQ(rx.hardware.offset, -0.007);
  EXPECT_FALSE(rx.hardware.k_dac.has_value());  // auto
  EXPECT_EQ(rx.electrode_radius, 0.002);
  EXPECT_EQ(rx.mode, DeviceMode::kPotential);
  EXPECT_EQ(rx.role, DeviceRole::kOscillator);
  // Tank and field.
  EXPECT_EQ(s.tank.size, Eigen::Vector3d(0.6, 0.3, 0.3));
  EXPECT_EQ(s.tank.water_conductivity, 0.05);
  EXPECT_EQ(s.tank.ground_position, Eigen::Vector3d(-0.3, 0.0, 0.0));
  EXPECT_EQ(s.field.cell_size, 0.005);
  EXPECT_EQ(s.field.water_depth, 0.3);  // = tank depth
  EXPECT_EQ(s.field.solver, FieldSolver::kAuto);
  EXPECT_EQ(s.simulation.seed, 1u);
}

TEST(SceneLoader, SelfCoupledDeviceDefaultsToSelfCalibratedK1) {
  const SceneSpec s = ParseScene(R"([field]
dimension = 2
[[device]]
name = "D"
emitter = { plus = [0.04, 0.01, 0.0], minus = [-0.04, 0.01, 0.0] }
receiver = { plus = [0.04, -0.01, 0.0], minus = [-0.04, -0.01, 0.0] }
)",
                                 "d.toml");
  EXPECT_FALSE(s.devices[0].oscillator.k1.has_value());
  EXPECT_EQ(s.devices[0].calibration.strategy, CalibrationStrategy::kSign);  // paper Part 2
}

TEST(SceneLoader, GroundAndWaterDepthFollowTheTankSize) {
  const SceneSpec s = ParseScene(std::string("[tank]\nsize = [1.0, 0.5, 0.2]\n") +
                                     (kBase + std::string(kBase).find("[field]")),
                                 "t.toml");
  EXPECT_EQ(s.tank.ground_position, Eigen::Vector3d(-0.5, 0.0, 0.0));
  EXPECT_EQ(s.field.water_depth, 0.2);
}

TEST(SceneLoader, KeyLocationsPointAtTheValues) {
  const SceneSpec s = ParseScene(kBase, "base.toml");
  EXPECT_EQ(s.simulation.loc.Of("duration").ToString(), "base.toml:2:12");
  EXPECT_EQ(s.devices[0].loc.Of("position").ToString(), "base.toml:9:12");
  // A defaulted key cites its table.
  EXPECT_EQ(s.simulation.loc.Of("dt").ToString(), "base.toml:1:1");
  EXPECT_FALSE(s.simulation.loc.Has("dt"));
}

TEST(SceneLoader, HolderFrameOfABodylessDeviceIsFoldedIntoWorldElectrodes) {
  const SceneSpec s = ParseScene(R"([field]
dimension = 2
[[device]]
name = "TX"
position = [0.1, -0.05, 0.0]
orientation_deg = [0.0, 0.0, 90.0]
receive = false
emitter = { plus = [0.04, 0.01, 0.0], minus = [-0.04, 0.01, 0.0] }
)",
                                 "h.toml");
  // Yaw 90 maps holder x -> world y and holder y -> world -x.
  constexpr double kTol = 1e-15;  // one rotation of 0.1 m coordinates
  const ElectrodePairSpec& e = *s.devices[0].emitter;
  EXPECT_NEAR(e.plus.x(), 0.1 - 0.01, kTol);
  EXPECT_NEAR(e.plus.y(), -0.05 + 0.04, kTol);
  EXPECT_NEAR(e.minus.x(), 0.1 - 0.01, kTol);
  EXPECT_NEAR(e.minus.y(), -0.05 - 0.04, kTol);
}

TEST(SceneLoader, DeviceOnABodyCannotAlsoGiveAHolderFrame) {
  const std::string e = ErrorOf(R"([[auv]]
name = "A"
shape = { kind = "sphere", radius = 0.02 }
[[device]]
name = "TX"
body = "A"
position = [0.1, 0.0, 0.0]
receive = false
emitter = { plus = [0.04, 0.0, 0.0], minus = [-0.04, 0.0, 0.0] }
)");
  EXPECT_THAT(e, HasSubstr("bad.toml:7:12:"));
  EXPECT_THAT(e, HasSubstr("uses the body's frame"));
}

TEST(SceneLoader, EventsAreSortedByTimeKeepingFileOrderAtEqualTimes) {
  const SceneSpec s = ParseScene(std::string(kBase) + R"(
[[event]]
time = 0.08
action = "device_off"
target = "TX"
[[event]]
time = 0.02
action = "set"
target = "TX"
parameter = "oscillator.k2"
value = 0.1
[[event]]
time = 0.08
action = "device_on"
target = "TX"
)",
                                 "e.toml");
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_EQ(s.events[0].action, EventAction::kSet);
  EXPECT_EQ(s.events[1].action, EventAction::kDeviceOff);
  EXPECT_EQ(s.events[2].action, EventAction::kDeviceOn);
}

// ---- Round trip ----------------------------------------------------------------------------

// A scene that sets (nearly) every key to a non-default value, so that a writer that drops
// or garbles a key makes the round trip fail.
const char* kRich = R"(title = "rich \"quoted\" title"
description = "every feature"

[simulation]
duration = 2.5
dt = 0.004
seed = 987654321

[tank]
size = [0.8, 0.5, 0.25]
water_conductivity = 0.3
water_density = 1020.0
ground_position = [0.4, 0.0, -0.1]

[field]
dimension = 3
cell_size = 0.01
solver = "pfmg"
tolerance = 1e-9
calibration = "homogeneous-tank"
resolve_distance = 0.003
resolve_every = 7
interpolate = false
coupling = "per-dipole"
reduction = "max"

[[auv]]
name = "A1"
shape = { kind = "compound", parts = [
  { kind = "capsule", radius = 0.03, length = 0.1, offset = [0.0, 0.0, 0.0] },
  { kind = "box", size = [0.02, 0.06, 0.01], offset = [-0.05, 0.0, 0.0], orientation_deg = [0.0, 0.0, 10.0] },
] }
position = [-0.2, 0.0, 0.0]
orientation_deg = [0.0, 0.0, 30.0]
mass = 0.5
inertia = [0.001, 0.002, 0.003]
drag_coefficient = 1.1
linear_damping = 0.2
angular_damping = 0.03
buoyancy = 1.05

[auv.motion]
kind = "velocity_setpoint"
velocity = [0.05, 0.0, 0.0]
gain = 3.0
max_force = 2.0
start_time = 0.1
stop_time = 2.0

[[auv]]
name = "A2"
shape = { kind = "cylinder", radius = 0.02, length = 0.12 }
motion = { kind = "circle", orient = "path", center = [0.15, 0.0, 0.0], radius = 0.1, period = 8.0, start_angle_deg = 90.0, clockwise = true }

[[obstacle]]
name = "rock"
shape = { kind = "sphere", radius = 0.025 }
position = [0.0, -0.18, 0.0]
conductivity = 2.5
present = false
motion = { kind = "waypoints", orient = "path", points = [[0.1, -0.18, 0.0], [0.2, -0.15, 0.0]], times = [1.0, 2.0] }

[[obstacle]]
name = "plank"
shape = { kind = "box", size = [0.05, 0.01, 0.05] }
position = [0.3, 0.2, 0.05]
motion = { kind = "constant_velocity", velocity = [0.0, -0.01, 0.0], angular_velocity = [0.0, 0.0, 0.1] }

[[obstacle]]
name = "pushed"
shape = { kind = "sphere", radius = 0.01 }
position = [-0.3, 0.2, 0.0]
velocity = [0.01, 0.0, 0.0]
motion = { kind = "force", force = [0.0, 0.0, 0.01], torque = [0.0, 0.001, 0.0], force_in_body_frame = true, start_time = 0.2 }

[[device]]
name = "D1"
body = "A1"
enabled = false
emitter = { plus = [0.1, 0.0, 0.0], minus = [-0.1, 0.0, 0.0] }
receiver = { plus = [0.06, 0.04, 0.0], minus = [-0.06, 0.04, 0.0] }
electrode_radius = 0.003

[device.oscillator]
alpha = 3.3
x0 = 0.05
k2 = -0.2
k1 = 0.12
k1_negative = 0.04
k1_offset = 0.001
k3 = 0.1
k4 = -0.05
divergence_limit = 50.0

[device.clock]
period = 0.004
frequency_offset = 0.2
drift = 0.01
start_phase = 0.25
jitter = 1e-5
pulse_duration = 0.003
read_delay = 0.0005

[device.hardware]
k_dac = 1500.0
dac_bits = 14
dac_voltage = 3.3
contact_resistance = 250.0
amplifier_gain = 20.0
gain_positive = 1.1
gain_negative = 0.9
input_range = 12.0
highpass_cutoff = 10.0
noise_rms = 0.002
offset = 0.001
adc_bits = 16
adc_range = 5.0
receive_scale = 0.01

[[device]]
name = "M"
position = [0.3, -0.05, 0.0]
orientation_deg = [0.0, 0.0, 90.0]
role = "mirror"
emitter = { plus = [0.04, 0.01, 0.0], minus = [-0.04, 0.01, 0.0] }
receiver = { plus = [0.04, -0.01, 0.0], minus = [-0.04, -0.01, 0.0] }
mirror = { delay = 2, gain = "auto", off_while_reading = false }
calibration = { strategy = "lookup_table", steps = 100, discard = 20, table_bins = 32, on_switch_on = false }

[[device]]
name = "D3"
position = [-0.3, -0.15, 0.0]
emitter = { plus = [0.04, 0.01, 0.0], minus = [-0.04, 0.01, 0.0] }
receiver = { plus = [0.04, -0.01, 0.0], minus = [-0.04, -0.01, 0.0] }
calibration = { strategy = "working_region", working_region = [-0.3, 0.25] }

[[device]]
name = "C1"
position = [0.0, 0.15, -0.05]
mode = "current"
emitter = { plus = [0.02, 0.0, 0.0], minus = [-0.02, 0.0, 0.0] }
current = { frequency = 333.0, amplitude = 0.5, phase_deg = 45.0, rms_window = 0.1, sample_rate = 40000.0 }

[[event]]
time = 0.5
action = "device_on"
target = "D1"

[[event]]
time = 1.0
action = "insert_body"
target = "rock"
position = [0.1, -0.18, 0.0]
orientation_deg = [0.0, 0.0, 45.0]

[[event]]
time = 1.5
action = "set"
target = "rock"
parameter = "conductivity"
value = 0.01

[[event]]
time = 2.0
action = "mirror_off"
target = "M"

[[event]]
time = 2.2
action = "remove_body"
target = "rock"

[output]
traces = false
trace_every = 3
summary = false

[[output.field_map]]
times = [0.0, 1.25]
quantity = "current_density"
device = "D1"
slice_axis = "y"
slice_position = 0.01
width = 640
isolines = false

[[output.plot]]
name = "p1"
quantity = "compensated"
devices = ["D1", "M"]
offsets = [0.5, 0.0]
from = 0.5
to = 2.0

[[output.plot]]
name = "z"
quantity = "impedance"
devices = ["C1"]
)";

TEST(SceneLoader, RichSceneIsValid) { EXPECT_EQ(ErrorOf(kRich), ""); }

TEST(SceneLoader, LoadWriteLoadGivesTheSameSpec) {
  const SceneSpec first = ParseScene(kRich, "rich.toml");
  const std::string resolved = WriteResolvedScene(first);
  const SceneSpec second = ParseScene(resolved, "rich.toml");
  EXPECT_TRUE(first == second) << resolved;
}

TEST(SceneLoader, RoundTripKeepsNonDefaultValues) {
  // Guards against a trivially equal round trip (e.g. both sides all defaults).
  const SceneSpec s = ParseScene(WriteResolvedScene(ParseScene(kRich, "rich.toml")), "r.toml");
  EXPECT_EQ(s.title, "rich \"quoted\" title");
  EXPECT_EQ(s.simulation.seed, 987654321u);
  EXPECT_EQ(s.field.solver, FieldSolver::kPfmg);
  EXPECT_EQ(s.field.calibration, FieldCalibration::kHomogeneousTank);
  ASSERT_EQ(s.bodies.size(), 5u);
  EXPECT_EQ(s.bodies[0].shape.parts.size(), 2u);
  EXPECT_EQ(s.bodies[0].shape.parts[1].orientation_deg.z(), 10.0);
  EXPECT_EQ(s.bodies[2].conductivity, 2.5);
  EXPECT_FALSE(s.bodies[2].present);
  EXPECT_EQ(s.devices[0].oscillator.k1_negative, 0.04);
  EXPECT_EQ(s.devices[0].hardware.k_dac, 1500.0);
  EXPECT_FALSE(s.devices[1].mirror.gain.has_value());
  EXPECT_EQ(s.devices[1].calibration.table_bins, 32);
  EXPECT_EQ(s.devices[2].calibration.working_region_max, 0.25);
  EXPECT_EQ(s.devices[3].current.frequency, 333.0);
  EXPECT_EQ(s.events[1].orientation_deg->z(), 45.0);
  EXPECT_EQ(s.output.field_maps[0].slice_axis, 'y');
  EXPECT_EQ(s.bodies[0].motion.stop_time, 2.0);
  EXPECT_TRUE(s.bodies[4].motion.force_in_body_frame);
  EXPECT_EQ(s.bodies[4].velocity.x(), 0.01);
  EXPECT_EQ(s.field.coupling, CouplingModel::kPerDipole);
  EXPECT_EQ(s.field.reduction, PerDipoleReduction::kMaxOverReceivers);
}

TEST(SceneLoader, CirclingBodyStartsOnItsCircleWhenPositionIsOmitted) {
  const SceneSpec s = ParseScene(kRich, "rich.toml");
  // center (0.15, 0, 0), radius 0.1, start angle 90 deg -> (0.15, 0.1, 0).
  constexpr double kTol = 1e-15;  // one cos/sin evaluation
  EXPECT_NEAR(s.bodies[1].position.x(), 0.15, kTol);
  EXPECT_NEAR(s.bodies[1].position.y(), 0.1, kTol);
}

}  // namespace
}  // namespace shoal::engine
