// End-to-end tests of `shoal plot` through its command-line interface: units per column, bad
// and extreme values, devices without values, envelope flags. The PNGs are decoded and checked.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "common/error.h"
#include "render/png_io.h"
#include "tests/tools/command_harness.h"

namespace shoal::tools {
namespace {

using ::testing::HasSubstr;
using testing::RunCommand;
using testing::TempDir;

std::string Write(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/traces.csv";
  std::ofstream(path) << text;
  return path;
}

std::string InputErrorOf(const std::vector<std::string>& args) {
  try {
    RunCommand(args);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// Pixels of the first lane colour (Okabe-Ito blue #0072B2).
int BluePixels(const render::Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 60; x < img.width; ++x) {
      const render::Rgba8 c = img.At(x, y);
      n += std::abs(c.r - 0x00) <= 12 && std::abs(c.g - 0x72) <= 12 && std::abs(c.b - 0xB2) <= 12;
    }
  return n;
}

TEST(PlotCommand, ExtremeFiniteValuesArePlottedWithoutAborting) {
  // ±1e308 (the values of the SIGABRT report), ±1.7e308 and the smallest subnormal.
  const std::string dir = TempDir("plot_extreme");
  const std::string csv = Write(dir,
                                "time,device,x,emitted,received\n"
                                "0,D1,1e308,0,0\n"
                                "0.1,D1,-1e308,0,0\n"
                                "0.2,D1,1.7e308,0,0\n"
                                "0.3,D1,-1.7e308,0,0\n"
                                "0.4,D1,4.9e-324,0,0\n");
  ASSERT_EQ(RunCommand({"plot", csv, "-o", dir + "/p.png", "--width", "500", "--height", "300"}), 0);
  const render::DecodedPng png = render::ReadPng(dir + "/p.png");
  EXPECT_EQ(png.image.width, 500);
  EXPECT_GT(BluePixels(png.image), 200);
}

TEST(PlotCommand, NonFiniteAndOverflowingValuesAreInputErrorsAtTheirCell) {
  const std::string dir = TempDir("plot_bad");
  const std::string head = "time,device,x,emitted,received\n0,D1,0.5,0,0\n";
  const std::string out = dir + "/p.png";
  // file:line:col of the cell, column name, value, what is allowed.
  EXPECT_THAT(InputErrorOf({"plot", Write(dir, head + "0.1,D1,inf,0,0\n"), "-o", out}),
              HasSubstr("traces.csv:3:8: column 'x': 'inf' is not a finite number"));
  EXPECT_THAT(InputErrorOf({"plot", Write(dir, head + "0.1,D1,nan,0,0\n"), "-o", out}),
              HasSubstr("traces.csv:3:8: column 'x': 'nan' is not a finite number"));
  EXPECT_THAT(InputErrorOf({"plot", Write(dir, head + "0.1,D1,-1e400,0,0\n"), "-o", out}),
              HasSubstr("traces.csv:3:8: column 'x': '-1e400' is beyond the largest double"));
  EXPECT_THAT(InputErrorOf({"plot", Write(dir, head + "1e999,D1,1,0,0\n"), "-o", out}),
              HasSubstr("traces.csv:3:1: column 'time': '1e999' is beyond the largest double"));
  EXPECT_THAT(InputErrorOf({"plot", Write(dir, head + "0.1,D1,abc,0,0\n"), "-o", out}),
              HasSubstr("traces.csv:3:8: column 'x': 'abc' is not a number"));
  EXPECT_THAT(InputErrorOf({"plot", Write(dir, head + "0.1,D1,1,0\n"), "-o", out}),
              HasSubstr("traces.csv:3:1: 4 columns; the header has 5"));
  EXPECT_THAT(InputErrorOf({"plot", Write(dir, head), "-o", out, "--quantity", "speed"}),
              HasSubstr("no column 'speed' for --quantity (plottable columns: x, emitted, received)"));
  EXPECT_FALSE(std::ifstream(out).good());  // nothing written
}

TEST(PlotCommand, EachColumnIsLabelledWithItsOwnUnit) {
  // D1 in potential mode (x set, impedance empty), D2 in current mode (x empty, impedance set).
  const std::string dir = TempDir("plot_units");
  const std::string csv = Write(dir,
                                "time,device,x,emitted,received,impedance\n"
                                "0,D1,0.1,0.2,0.01,\n"
                                "0,D2,,2.5,0.001,2500\n"
                                "0.1,D1,0.3,0.4,0.02,\n"
                                "0.1,D2,,2.4,0.0011,2400\n");
  auto unit_of = [&](const std::string& q) {
    const std::string out = dir + "/" + q + ".png";
    EXPECT_EQ(RunCommand({"plot", csv, "-o", out, "--quantity", q}), 0);
    return render::ReadPng(out).metadata.at("unit");
  };
  EXPECT_EQ(unit_of("x"), "map units");                 // D2 has no x: left out
  EXPECT_EQ(unit_of("emitted"), "map units, V");        // D1 map units, D2 RMS drive voltage
  EXPECT_EQ(unit_of("received"), "map units, A");       // D2 RMS current
  EXPECT_EQ(unit_of("impedance"), "Ohm");               // only D2 has values
}

TEST(PlotCommand, ColumnWithoutAnyValueIsAnInputError) {
  const std::string dir = TempDir("plot_empty");
  const std::string csv = Write(dir, "time,device,x,emitted,received,impedance\n0,D1,0.1,0.2,0.01,\n");
  EXPECT_THAT(InputErrorOf({"plot", csv, "-o", dir + "/p.png", "--quantity", "impedance"}),
              HasSubstr("column 'impedance' has no values for any device"));
}

TEST(PlotCommand, EnvelopeFlagsExcludeEachOther) {
  const std::string dir = TempDir("plot_env");
  const std::string csv = Write(dir, "time,device,x,emitted,received\n0,D1,0.1,0,0\n1,D1,0.2,0,0\n");
  EXPECT_THAT(InputErrorOf({"plot", csv, "-o", dir + "/p.png", "--envelope", "--no-envelope"}),
              HasSubstr("--envelope: and --no-envelope exclude each other"));
  EXPECT_EQ(RunCommand({"plot", csv, "-o", dir + "/p.png", "--envelope"}), 0);
}

}  // namespace
}  // namespace shoal::tools
