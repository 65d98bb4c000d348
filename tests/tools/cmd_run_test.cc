// `shoal run` and `shoal check` end to end (in-process): the output folder's files, their
// formats, and what they say against independent references (the insulating box's exact
// Green's function for R, the scripted path for bodies.csv, the coupling-gain definition of
// engine/coupling.h for g).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "field/vti_reader.h"
#include "tests/field/internal/neumann_box_green.h"
#include "tests/tools/command_harness.h"

namespace shoal::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;

// Three world-fixed devices in a small insulating 3D tank: D1 and D2 emit and receive, D3 only
// listens. Electrodes on cell corners of the 1 cm grid.
constexpr const char* kTank3d = R"(
[simulation]
duration = 0.02
dt = 0.01
seed = 3

[tank]
size = [0.24, 0.12, 0.12]
water_conductivity = 0.05

[field]
dimension = 3
cell_size = 0.01

[[device]]
name = "D1"
position = [-0.06, 0.0, 0.0]
emitter = { plus = [0.02, 0.0, 0.0], minus = [-0.02, 0.0, 0.0] }
receiver = { plus = [0.02, 0.02, 0.0], minus = [-0.02, 0.02, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, k2 = 0.0 }

[[device]]
name = "D2"
position = [0.06, 0.0, 0.0]
emitter = { plus = [0.02, 0.0, 0.0], minus = [-0.02, 0.0, 0.0] }
receiver = { plus = [0.02, 0.02, 0.0], minus = [-0.02, 0.02, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, k2 = 0.0 }

[[device]]
name = "D3"
position = [0.0, -0.03, 0.0]
emit = false
receiver = { plus = [0.02, 0.0, 0.0], minus = [-0.02, 0.0, 0.0] }

[[output.field_map]]
times = [0.0, 0.02]
)";

std::string WriteScene(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/scene.toml";
  std::ofstream(path) << text;
  return path;
}

// A CSV as rows of cells (header row first).
std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadFile(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

struct Tank3dRun {
  std::string out;
  std::vector<std::vector<std::string>> couplings, traces;
};

const Tank3dRun& RunTank3d() {
  static const Tank3dRun run = [] {
    Tank3dRun r;
    const std::string dir = TempDir("shoal_cmd_run_tank3d");
    r.out = dir + "/out";
    EXPECT_EQ(RunCommand({"run", WriteScene(dir, kTank3d), "-o", r.out, "-q"}), 0);
    r.couplings = ReadCsv(r.out + "/couplings.csv");
    r.traces = ReadCsv(r.out + "/traces.csv");
    return r;
  }();
  return run;
}

// The row (emitter, receiver) of the solve at `time`.
const std::vector<std::string>* Coupling(const Tank3dRun& r, const std::string& time,
                                         const std::string& emitter, const std::string& receiver) {
  for (const auto& row : r.couplings) {
    if (row.size() >= 5 && row[0] == time && row[1] == emitter && row[2] == receiver) return &row;
  }
  return nullptr;
}

TEST(RunCommand, CouplingsHaveOneRowPerSolveAndDevicePair) {
  const Tank3dRun& r = RunTank3d();
  ASSERT_FALSE(r.couplings.empty());
  EXPECT_EQ(r.couplings[0],
            (std::vector<std::string>{"time", "emitter", "receiver", "transfer_resistance_ohm",
                                      "gain"}));
  // Two solves (t = 0 and the end, nothing moves) x 2 emitters x 3 receivers.
  EXPECT_EQ(r.couplings.size(), 1u + 2 * 2 * 3);
  for (const char* t : {"0", "0.02"}) {
    for (const char* e : {"D1", "D2"}) {
      for (const char* q : {"D1", "D2", "D3"}) EXPECT_NE(Coupling(r, t, e, q), nullptr) << t << e << q;
    }
  }
}

TEST(RunCommand, TransferResistanceFollowsTheBoxGreenFunctionWithItsSign) {
  const Tank3dRun& r = RunTank3d();
  // World frame: the tank is centred at 0; the exact solution's box starts at its low corner.
  const Eigen::Vector3d size(0.24, 0.12, 0.12), c = size / 2;
  const Eigen::Vector3d d1(-0.06, 0, 0), d2(0.06, 0, 0), d3(0, -0.03, 0);
  const Eigen::Vector3d ep = d1 + c + Eigen::Vector3d(0.02, 0, 0),
                        em = d1 + c - Eigen::Vector3d(0.02, 0, 0);
  struct Expect {
    const char* receiver;
    Eigen::Vector3d plus, minus;
  };
  const Expect cases[] = {
      {"D2", d2 + c + Eigen::Vector3d(0.02, 0.02, 0), d2 + c + Eigen::Vector3d(-0.02, 0.02, 0)},
      {"D3", d3 + c + Eigen::Vector3d(0.02, 0, 0), d3 + c + Eigen::Vector3d(-0.02, 0, 0)},
      {"D1", d1 + c + Eigen::Vector3d(0.02, 0.02, 0), d1 + c + Eigen::Vector3d(-0.02, 0.02, 0)},
  };
  // Which electrode is plus, which pair emits and the sign: the 1 cm grid is a few percent off
  // for these pairs (6% for D2; the accuracy itself is docs/field-accuracy.md's subject), far
  // from the 200% of a swapped pair or the factor of a wrong unit.
  constexpr double kSemantics = 0.25;
  for (const Expect& e : cases) {
    const double exact = field::testing::NeumannBoxTransfer(size, 0.05, ep, em, e.plus, e.minus);
    if (std::string(e.receiver) == "D1") continue;  // D1's own receiver: the self row is R_self
    const auto* row = Coupling(r, "0", "D1", e.receiver);
    ASSERT_NE(row, nullptr);
    const double R = std::stod((*row)[3]);
    EXPECT_NEAR(R / exact, 1.0, kSemantics) << e.receiver << ": R = " << R << ", exact " << exact;
  }
}

TEST(RunCommand, SelfRowGivesTheEmitterSelfResistanceAndGainsFollowTheirDefinition) {
  const Tank3dRun& r = RunTank3d();
  const auto* self = Coupling(r, "0", "D1", "D1");
  const auto* to2 = Coupling(r, "0", "D1", "D2");
  const auto* to3 = Coupling(r, "0", "D1", "D3");
  ASSERT_TRUE(self && to2 && to3);
  const double r11 = std::stod((*self)[3]), r21 = std::stod((*to2)[3]);
  // Two 2 mm spheres 4 cm apart in 0.05 S/m (2 / (4 pi sigma a) - 2 / (4 pi sigma d)) plus
  // 2 x 100 Ohm contact; the walls add a little (the closest is 2.5 cm away).
  const double spheres = 2 / (4 * M_PI * 0.05 * 0.002) - 2 / (4 * M_PI * 0.05 * 0.04) + 200.0;
  EXPECT_NEAR(r11 / spheres, 1.0, 0.03);
  EXPECT_GT(r11, 100 * std::abs(r21));
  // engine/coupling.h: g_ij = R_ij / R_jj * G_i * V_u,j / S_i; identical chains (G = 10,
  // receive_scale auto = V_u) give g = 10 R_ij / R_jj.
  EXPECT_NEAR(std::stod((*to2)[4]), 10 * r21 / r11, 1e-12 * std::abs(10 * r21 / r11));
}

TEST(RunCommand, TracesUseShortestNumbersAndBlankEmittedForListeners) {
  const Tank3dRun& r = RunTank3d();
  ASSERT_FALSE(r.traces.empty());
  EXPECT_EQ(r.traces[0], (std::vector<std::string>{"time", "device", "x", "emitted", "received"}));
  bool listener = false;
  for (size_t k = 1; k < r.traces.size(); ++k) {
    const auto& row = r.traces[k];
    ASSERT_EQ(row.size(), 5u);
    EXPECT_LE(row[0].size(), 22u) << row[0];
    EXPECT_EQ(std::strtod(row[0].c_str(), nullptr), std::stod(row[0]));
    if (row[1] == "D3") {
      listener = true;
      EXPECT_EQ(row[3], "");
    } else {
      EXPECT_NE(row[3], "");
    }
  }
  EXPECT_TRUE(listener);
  EXPECT_EQ(r.traces[1][0], "0");
  // The 2 ms clock: the second tick of a device at 0.002 s, printed as such.
  bool tick2 = false;
  for (const auto& row : r.traces) tick2 |= row[0] == "0.002";
  EXPECT_TRUE(tick2);
}

TEST(RunCommand, MapsAtTheStartAndTheEndAreNamedByTheirTimes) {
  const Tank3dRun& r = RunTank3d();
  for (const char* f : {"field_start_t0.png", "field_end_t0.02.png", "field_t0_potential_z0.png",
                        "field_t0.02_potential_z0.png"}) {
    EXPECT_TRUE(fs::exists(r.out + "/" + f)) << f;
  }
}

TEST(RunCommand, FieldsAreSavedAsVtkImageDataWithASeries) {
  const Tank3dRun& r = RunTank3d();
  const std::string pvd = ReadFile(r.out + "/fields.pvd");
  EXPECT_THAT(pvd, HasSubstr("timestep=\"0\" part=\"0\" file=\"fields/field_t0.vti\""));
  EXPECT_THAT(pvd, HasSubstr("timestep=\"0.02\" part=\"0\" file=\"fields/field_t0.02.vti\""));
  const field::VtiImage img = field::ReadVti(r.out + "/fields/field_t0.02.vti");
  EXPECT_EQ(img.nx, 24);
  EXPECT_EQ(img.ny, 12);
  EXPECT_EQ(img.nz, 12);
  EXPECT_EQ(img.origin.x(), -0.12);
  for (const char* name : {"potential", "field", "current_density", "conductivity", "active"}) {
    EXPECT_NE(img.Find(name), nullptr) << name;
  }
  // The drive's potential: |phi| within the DAC's 5 V (plus the grid's self-potential of the
  // electrode cells, which is smaller than the pair's continuum self-voltage).
  double peak = 0;
  for (double v : img.Find("potential")->values) peak = std::max(peak, std::abs(v));
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(peak, 5.0);
  EXPECT_THAT(ReadFile(r.out + "/fields/field_t0.02.json"), HasSubstr("\"electrodes\""));
}

TEST(RunCommand, SummaryListsFiguresAndCompleteRunHasNoMarker) {
  const Tank3dRun& r = RunTank3d();
  EXPECT_FALSE(fs::exists(r.out + "/RUN_INCOMPLETE"));
  const std::string s = ReadFile(r.out + "/summary.json");
  EXPECT_THAT(s, HasSubstr("\"status\": \"complete\""));
  EXPECT_THAT(s, HasSubstr("field_end_t0.02.png"));
}

TEST(RenderCommand, DrawsAFinishedRunsSavedFieldWithoutSimulating) {
  const Tank3dRun& r = RunTank3d();
  const std::string png = TempDir("shoal_render_saved") + "/map.png";
  EXPECT_EQ(RunCommand({"render", r.out, "--at", "0.02", "-o", png}), 0);
  EXPECT_GT(fs::file_size(png), 1000u);
  try {
    RunCommand({"render", r.out, "--at", "0.01", "-o", png});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("saved times: 0, 0.02"));
  }
}

TEST(RunCommand, BodiesFollowTheirScriptedPathEveryStep) {
  const std::string dir = TempDir("shoal_cmd_run_bodies");
  const std::string scene = R"(
[simulation]
duration = 0.05
dt = 0.01

[tank]
size = [0.4, 0.2, 0.1]

[field]
dimension = 2
cell_size = 0.01

[[obstacle]]
name = "ball"
shape = { kind = "sphere", radius = 0.02 }
position = [-0.1, 0.05, 0.0]
motion = { kind = "constant_velocity", velocity = [0.2, 0.0, 0.0] }

[[device]]
name = "D1"
position = [0.1, -0.05, 0.0]
emitter = { plus = [0.03, 0.0, 0.0], minus = [-0.03, 0.0, 0.0] }
receiver = { plus = [0.03, 0.02, 0.0], minus = [-0.03, 0.02, 0.0] }
)";
  ASSERT_EQ(RunCommand({"run", WriteScene(dir, scene), "-o", dir + "/out", "-q", "--no-render"}), 0);
  const auto rows = ReadCsv(dir + "/out/bodies.csv");
  ASSERT_EQ(rows[0], (std::vector<std::string>{"time", "body", "x", "y", "z", "qw", "qx", "qy",
                                                "qz", "vx", "vy", "vz"}));
  ASSERT_EQ(rows.size(), 1u + 6);  // t = 0 and five steps
  for (size_t k = 1; k < rows.size(); ++k) {
    const double t = std::stod(rows[k][0]);
    EXPECT_EQ(rows[k][1], "ball");
    constexpr double kBulletFloat = 1e-6;  // [m] Bullet keeps poses in single precision
    EXPECT_NEAR(std::stod(rows[k][2]), -0.1 + 0.2 * t, kBulletFloat) << "t = " << t;
    EXPECT_NEAR(std::stod(rows[k][3]), 0.05, kBulletFloat);
    EXPECT_NEAR(std::stod(rows[k][5]), 1.0, 1e-12);  // qw: no rotation
  }
  EXPECT_EQ(rows[3][0], "0.02");
}

TEST(RunCommand, SetOverridesAKeyTheFileDoesNotWrite) {
  const std::string dir = TempDir("shoal_cmd_run_set");
  const std::string scene = WriteScene(dir, kTank3d);
  ASSERT_EQ(RunCommand({"run", scene, "-o", dir + "/out", "-q", "--no-render", "--set",
                        "simulation.seed=9", "--set", "device.D2.oscillator.k2=0.1", "--set",
                        "field.tolerance=1e-9"}),
            0);
  const std::string resolved = ReadFile(dir + "/out/scene.resolved.toml");
  EXPECT_THAT(resolved, HasSubstr("seed = 9"));
  EXPECT_THAT(resolved, HasSubstr("k2 = 0.1"));
  EXPECT_THAT(resolved, HasSubstr("tolerance = 1e-09"));
}

TEST(RunCommand, BadSetValueIsAnInputErrorNamingTheOption) {
  const std::string dir = TempDir("shoal_cmd_run_badset");
  const std::string scene = WriteScene(dir, kTank3d);
  try {
    RunCommand({"run", scene, "-o", dir + "/out", "--set", "field.cell_size=-1"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("--set field.cell_size=-1: "));
  }
  try {
    RunCommand({"run", scene, "-o", dir + "/out", "--set", "device.D9.oscillator.k2=1"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no entry 'D9'"));
  }
}

TEST(CheckCommand, ValidSceneExitsZeroWithoutWritingAnything) {
  const std::string dir = TempDir("shoal_cmd_check");
  const std::string scene = WriteScene(dir, kTank3d);
  EXPECT_EQ(RunCommand({"check", scene, "-q"}), 0);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);  // the scene itself
}

TEST(CheckCommand, BadSceneIsAnInputErrorWithItsLocation) {
  const std::string dir = TempDir("shoal_cmd_check_bad");
  std::string text = kTank3d;
  text.replace(text.find("cell_size = 0.01"), 16, "cell_size = 0.5");
  const std::string scene = WriteScene(dir, text);
  try {
    RunCommand({"check", scene});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.toml:13:"));
  }
}

}  // namespace
}  // namespace shoal::tools
