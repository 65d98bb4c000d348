// End-to-end tests of `shoal orbit`, `shoal bifurcation` and `shoal paper` through their
// command-line interface (tests/tools/command_harness.h).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "render/png_io.h"
#include "tests/tools/command_harness.h"

namespace shoal::tools {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;

constexpr double kAlpha = 3.1;

struct Row {
  long step;
  int device;
  double x;
  double received;
};

std::vector<Row> ReadOrbit(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,device,x,received");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r{};
    char c1, c2, c3;
    std::istringstream ls(line);
    ls >> r.step >> c1 >> r.device >> c2 >> r.x >> c3 >> r.received;
    rows.push_back(r);
  }
  return rows;
}

// x(n, i) from orbit rows (m devices per step).
double X(const std::vector<Row>& rows, int m, long n, int i) { return rows[n * m + i].x; }

std::string InputErrorOf(const std::vector<std::string>& args) {
  try {
    RunCommand(args);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(OrbitCommand, SingleMapSettlesOnClosedFormTwoCycle) {
  const std::string out = TempDir("orbit1") + "/o.csv";
  ASSERT_EQ(RunCommand({"orbit", "--alpha", "3.1", "--steps", "2000", "-o", out}), 0);
  const auto rows = ReadOrbit(out);
  ASSERT_EQ(rows.size(), 2001u);
  // 2-cycle of the transformed map: logistic 2-cycle shifted by (a-1)/a.
  const double d = std::sqrt((kAlpha + 1) * (kAlpha - 3));
  const double hi = (kAlpha + 1 + d) / (2 * kAlpha) - (kAlpha - 1) / kAlpha;
  const double lo = (kAlpha + 1 - d) / (2 * kAlpha) - (kAlpha - 1) / kAlpha;
  EXPECT_NEAR(std::max(rows[1999].x, rows[2000].x), hi, 1e-13);
  EXPECT_NEAR(std::min(rows[1999].x, rows[2000].x), lo, 1e-13);
  EXPECT_EQ(rows[0].x, 0.1);         // default x0 (fig:timeOsciDiagram1)
  EXPECT_EQ(rows[5].received, 0.0);  // no coupling: exactly nothing received
}

TEST(OrbitCommand, ReceivedTermIsThePerDipoleSum) {
  const std::string out = TempDir("orbit2") + "/o.csv";
  ASSERT_EQ(RunCommand({"orbit", "--m", "3", "--coupling", "per-dipole", "--gains",
                        "0.1,-0.05,0.02", "--x0", "0.1,0.05,-0.02", "--steps", "50", "-o", out}),
            0);
  const auto rows = ReadOrbit(out);
  ASSERT_EQ(rows.size(), 51u * 3);
  for (long n = 0; n <= 50; ++n) {
    const double s = 0.1 * X(rows, 3, n, 0) - 0.05 * X(rows, 3, n, 1) + 0.02 * X(rows, 3, n, 2);
    for (int i = 0; i < 3; ++i) {
      // Difference of O(0.1) values: a few ulps.
      EXPECT_NEAR(rows[n * 3 + i].received, s, 1e-15) << "n=" << n << " i=" << i;
    }
  }
}

TEST(OrbitCommand, ReceivedTermIsTheMatrixProduct) {
  const std::string dir = TempDir("orbit3");
  {
    std::ofstream f(dir + "/g.csv");
    f << "# G(i, j): emitter j -> receiver i\n0, 0.1\n0.2, 0\n";
  }
  const std::string out = dir + "/o.csv";
  ASSERT_EQ(RunCommand({"orbit", "--m", "2", "--coupling", "matrix", "--gain-matrix",
                        dir + "/g.csv", "--x0", "0.1,0.05", "--steps", "20", "-o", out}),
            0);
  const auto rows = ReadOrbit(out);
  for (long n = 0; n <= 20; ++n) {
    EXPECT_NEAR(rows[n * 2].received, 0.1 * X(rows, 2, n, 1), 1e-15);
    EXPECT_NEAR(rows[n * 2 + 1].received, 0.2 * X(rows, 2, n, 0), 1e-15);
  }
}

TEST(OrbitCommand, MirrorReturnsTheCommonSignalTwoStepsLate) {
  // eq:coupl12 with gamma = 2, gain 2: received_n = S_n + 2 S_{n-2}, S_n = sum g^j x^j_n,
  // and no mirror term while n - gamma < 0.
  const std::string out = TempDir("orbit4") + "/o.csv";
  ASSERT_EQ(RunCommand({"orbit", "--m", "2", "--coupling", "per-dipole", "--gains", "-0.01,-0.012",
                        "--mirror", "--mirror-delay", "2", "--mirror-gain", "2", "--x0",
                        "0.05,0.02", "--steps", "40", "-o", out}),
            0);
  const auto rows = ReadOrbit(out);
  auto S = [&](long n) { return -0.01 * X(rows, 2, n, 0) - 0.012 * X(rows, 2, n, 1); };
  for (long n = 0; n <= 40; ++n) {
    const double expected = S(n) + (n >= 2 ? 2 * S(n - 2) : 0.0);
    EXPECT_NEAR(rows[n * 2].received, expected, 1e-15) << "n=" << n;
  }
}

TEST(OrbitCommand, DelayedFeedbackIsNotCountedAsReceived) {
  // A single map with k3, k4: the delayed terms are the device's own, received stays 0 and
  // x_{n+1} = f(x_n) + k3 x_{n-1} + k4 x_{n-2} (x_{-1} = x_{-2} = x_0).
  const std::string out = TempDir("orbit5") + "/o.csv";
  ASSERT_EQ(RunCommand({"orbit", "--k3", "0.45", "--k4", "-0.2", "--x0", "0.05", "--steps", "30",
                        "-o", out}),
            0);
  const auto rows = ReadOrbit(out);
  std::vector<double> x{0.05, 0.05, 0.05};
  for (int n = 0; n < 30; ++n) {
    const size_t i = x.size() - 1;
    x.push_back(x[i] * (2 - kAlpha * x[i] - kAlpha) + 0.45 * x[i - 1] - 0.2 * x[i - 2]);
  }
  for (int n = 0; n <= 30; ++n) {
    EXPECT_NEAR(rows[n].x, x[n + 2], 1e-15);
    EXPECT_NEAR(rows[n].received, 0.0, 1e-15);
  }
}

TEST(OrbitCommand, BadValuesNameTheOptionAndRange) {
  const std::string out = TempDir("orbit6") + "/o.csv";
  EXPECT_THAT(InputErrorOf({"orbit", "--m", "0", "-o", out}),
              HasSubstr("--m = 0; must be an integer in [1, 1000000]"));
  EXPECT_THAT(InputErrorOf({"orbit", "--alpha", "nan", "-o", out}),
              HasSubstr("--alpha = nan; must be a finite number"));
  EXPECT_THAT(InputErrorOf({"orbit", "--steps", "0", "-o", out}),
              HasSubstr("--steps = 0; must be in [1, 100000000]"));
  EXPECT_THAT(InputErrorOf({"orbit", "--coupling", "star", "-o", out}),
              HasSubstr("--coupling = 'star'; must be one of none, per-dipole, matrix, neighbour"));
  EXPECT_THAT(InputErrorOf({"orbit", "--m", "3", "--coupling", "per-dipole", "--gains", "0.1,0.2",
                            "-o", out}),
              HasSubstr("--gains has 2 values; must have --m = 3 values"));
  EXPECT_THAT(InputErrorOf({"orbit", "--m", "2", "--coupling", "per-dipole", "--random-gains",
                            "--mirror", "--mirror-delay", "-1", "-o", out}),
              HasSubstr("--mirror-delay = -1; must be an integer in [0, 1000000]"));
  EXPECT_THAT(InputErrorOf({"orbit", "--x0-lo", "0.2", "--x0-hi", "0.1", "-o", out}),
              HasSubstr("--x0-lo = 0.2; must be <= --x0-hi = 0.1"));
  EXPECT_THAT(InputErrorOf({"orbit", "--mirror", "-o", out}),
              HasSubstr("--mirror without --mirror-gains needs --coupling = per-dipole"));
  EXPECT_TRUE(ReadFile(out).empty());  // nothing written on bad input
}

TEST(OrbitCommand, GainMatrixErrorsCiteFileLineAndColumn) {
  const std::string dir = TempDir("orbit7");
  {
    std::ofstream f(dir + "/g.csv");
    f << "0, 0.1\n0.2,abc\n";
  }
  EXPECT_THAT(InputErrorOf({"orbit", "--m", "2", "--coupling", "matrix", "--gain-matrix",
                            dir + "/g.csv", "-o", dir + "/o.csv"}),
              HasSubstr(dir + "/g.csv:2:5: gain 'abc' is not a finite number"));
}

TEST(OrbitCommand, DivergenceIsANumericalErrorAndKeepsTheFiniteSteps) {
  const std::string out = TempDir("orbit8") + "/o.csv";
  EXPECT_THROW(RunCommand({"orbit", "--x0", "0.9", "--steps", "100", "-o", out}), NumericalError);
  const auto text = ReadFile(out);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  EXPECT_THAT(text, HasSubstr("0,0,0.90000000000000002"));
}

// Vertical extent [px] of the pixels near `colour` in column x (-1 when none).
int SpanInColumn(const render::Image& img, int x, render::Rgba8 colour) {
  int lo = 1 << 30, hi = -1;
  for (int y = 0; y < img.height; ++y) {
    const render::Rgba8 c = img.At(x, y);
    if (std::abs(c.r - colour.r) <= 12 && std::abs(c.g - colour.g) <= 12 && std::abs(c.b - colour.b) <= 12) {
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  }
  return hi < 0 ? -1 : hi - lo + 1;
}

TEST(OrbitCommand, PngDrawsEachDeviceInItsLaneAndTheTwoCycleAsABand) {
  // Two uncoupled devices at alpha = 3.1: device 0 starts on the 2-cycle (x0 = its low value),
  // device 1 at 0.1 and settles on it. 3000 steps in ~900 pixel columns: each lane is drawn as
  // its min/max envelope, so the settled 2-cycle is a band of equal height in both lanes
  // (shared scale), device 0 above device 1, and only the PNG is written.
  const double d = std::sqrt((kAlpha + 1) * (kAlpha - 3));
  const double lo = (kAlpha + 1 - d) / (2 * kAlpha) - (kAlpha - 1) / kAlpha;
  const std::string dir = TempDir("orbit_png");
  ASSERT_EQ(RunCommand({"orbit", "--m", "2", "--x0", fmt::format("{:.17g},0.1", lo), "--steps",
                        "3000", "--png", dir + "/o.png", "--png-width", "1000", "--png-height",
                        "500"}),
            0);
  EXPECT_FALSE(std::ifstream(dir + "/o.csv").good());
  const render::DecodedPng png = render::ReadPng(dir + "/o.png");
  ASSERT_EQ(png.image.width, 1000);
  ASSERT_EQ(png.image.height, 500);
  const render::Rgba8 blue{0x00, 0x72, 0xB2, 255}, vermillion{0xD5, 0x5E, 0x00, 255};
  const int right = 900;  // a column near the end of the time axis: both devices settled
  const int band0 = SpanInColumn(png.image, right, blue), band1 = SpanInColumn(png.image, right, vermillion);
  ASSERT_GT(band0, 20);
  constexpr int kBandTol = 2;  // px: envelope edges and anti-aliasing
  EXPECT_NEAR(band0, band1, kBandTol);
  EXPECT_NEAR(SpanInColumn(png.image, 150, blue), band0, kBandTol);  // on the cycle from step 0
}

TEST(OrbitCommand, NeedsACsvOrAPngToWrite) {
  EXPECT_THAT(InputErrorOf({"orbit", "--steps", "10"}),
              HasSubstr("give -o/--output (CSV file) and/or --png (PNG file)"));
  EXPECT_THAT(InputErrorOf({"orbit", "--png", TempDir("orbit_png2") + "/o.png", "--png-width", "10"}),
              HasSubstr("--png-width x --png-height: plot size 10x768 px"));
}

// ----------------------------------------------------------------------------------------

TEST(BifurcationCommand, SingleAlphaGivesTheClosedFormTwoCycle) {
  const std::string out = TempDir("bif1") + "/b.csv";
  ASSERT_EQ(
      RunCommand({"bifurcation", "--param", "alpha", "--from", "3.1", "--to", "3.1", "--values",
                  "1", "--attempts", "5", "--transient", "3000", "--keep", "4", "-o", out}),
      0);
  std::istringstream in(ReadFile(out));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "param,x");
  const double d = std::sqrt((kAlpha + 1) * (kAlpha - 3));
  const double hi = (kAlpha + 1 + d) / (2 * kAlpha) - (kAlpha - 1) / kAlpha;
  const double lo = (kAlpha + 1 - d) / (2 * kAlpha) - (kAlpha - 1) / kAlpha;
  int n = 0;
  while (std::getline(in, line)) {
    double p = 0, x = 0;
    char c;
    std::istringstream(line) >> p >> c >> x;
    EXPECT_EQ(p, 3.1);
    EXPECT_NEAR(std::min(std::abs(x - hi), std::abs(x - lo)), 0.0, 1e-13);
    ++n;
  }
  EXPECT_EQ(n, 20);
}

TEST(BifurcationCommand, OutputIsIdenticalForAnyThreadCount) {
  const std::string dir = TempDir("bif2");
  const std::vector<std::string> base{
      "bifurcation", "--m", "5",          "--coupling", "per-dipole",  "--random-gains",
      "--param",     "e",   "--from",     "-0.03",      "--to",        "0.01",
      "--values",    "21",  "--attempts", "7",          "--transient", "300",
      "--keep",      "8",   "-o"};
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto a = base;
  a.push_back(dir + "/one.csv");
  ASSERT_EQ(RunCommand(a), 0);
  omp_set_num_threads(2);
  auto b = base;
  b.push_back(dir + "/two.csv");
  ASSERT_EQ(RunCommand(b), 0);
  omp_set_num_threads(saved);
  const std::string one = ReadFile(dir + "/one.csv"), two = ReadFile(dir + "/two.csv");
  EXPECT_GT(one.size(), 21u * 7 * 8 * 10);
  EXPECT_EQ(one, two);
}

TEST(BifurcationCommand, BadValuesNameTheOptionAndRange) {
  const std::string out = TempDir("bif3") + "/b.csv";
  EXPECT_THAT(InputErrorOf({"bifurcation", "--values", "0", "-o", out}),
              HasSubstr("--values = 0; must be in [1, 1000000]"));
  EXPECT_THAT(InputErrorOf({"bifurcation", "--param", "beta", "-o", out}),
              HasSubstr("--param = 'beta'; must be one of alpha, k2, k3, k4, e, m, gamma"));
  EXPECT_THAT(InputErrorOf({"bifurcation", "--param", "k2", "-o", out}),
              HasSubstr("--param = k2 needs --coupling = neighbour"));
  EXPECT_THAT(InputErrorOf({"bifurcation", "--param", "m", "--from", "2.5", "--to", "4",
                            "--coupling", "per-dipole", "--random-gains", "-o", out}),
              HasSubstr("--param = m: --from = 2.5, --to = 4; must be integers in [1, 1000000]"));
  EXPECT_THAT(InputErrorOf({"bifurcation", "--param", "gamma", "-o", out}),
              HasSubstr("--param = gamma needs --mirror"));
  EXPECT_THAT(InputErrorOf({"bifurcation", "--keep", "0", "-o", out}),
              HasSubstr("--keep = 0; must be in [1, 1e7]"));
  EXPECT_THAT(InputErrorOf({"bifurcation", "--device", "1", "-o", out}),
              HasSubstr("--device = 1; must be in [0, m - 1]"));
  EXPECT_THAT(
      InputErrorOf({"bifurcation", "--values", "1", "--from", "3", "--to", "3.5", "-o", out}),
      HasSubstr("--values = 1 with --from = 3 != --to = 3.5"));
}

TEST(BifurcationCommand, SweepOverMKeepsEveryDeviceCountInTheCsv) {
  const std::string out = TempDir("bif4") + "/b.csv";
  ASSERT_EQ(RunCommand({"bifurcation", "--coupling", "per-dipole",  "--random-gains",
                        "--param",     "m",          "--from",      "2",
                        "--to",        "6",          "--values",    "5",
                        "--attempts",  "3",          "--transient", "100",
                        "--keep",      "2",          "-o",          out}),
            0);
  std::istringstream in(ReadFile(out));
  std::string line;
  std::getline(in, line);
  std::vector<int> count(7, 0);
  while (std::getline(in, line)) ++count[std::stoi(line.substr(0, line.find(',')))];
  for (int m = 2; m <= 6; ++m) EXPECT_EQ(count[m], 6) << "m = " << m;  // 3 attempts x 2 kept
}

TEST(PaperCommand, WritesMarkdownAndJsonWithEveryVerdict) {
  const std::string dir = TempDir("paper");
  ASSERT_EQ(RunCommand({"paper", "-o", dir, "--attempts", "6", "--coll-steps", "800", "--transient",
                        "400"}),
            0);
  const auto json = nlohmann::json::parse(ReadFile(dir + "/paper-claims.json"));
  ASSERT_TRUE(json.contains("claims"));
  const std::string md = ReadFile(dir + "/paper-claims.md");
  EXPECT_EQ(json["options"]["attempts"], 6);
  for (const auto& c : json["claims"]) {
    const std::string v = c["verdict"];
    EXPECT_TRUE(v == "holds" || v == "fails" || v == "holds only under a stated reading" ||
                v == "ambiguous")
        << v;
    EXPECT_THAT(md, HasSubstr(c["id"].get<std::string>()));
  }
  EXPECT_GE(json["claims"].size(), 20u);
  EXPECT_THAT(InputErrorOf({"paper", "-o", dir, "--attempts", "0"}),
              HasSubstr("--attempts = 0; must be an integer in [1, 100000]"));
}

}  // namespace
}  // namespace shoal::tools
