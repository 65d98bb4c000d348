// End-to-end tests of `shoal render` and `shoal bifurcation --png` through their command-line
// interface (tests/tools/command_harness.h). main() maps the InputError these throw to exit 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "render/png_io.h"
#include "tests/tools/command_harness.h"

namespace shoal::tools {
namespace {

using ::testing::HasSubstr;
using testing::RunCommand;
using testing::TempDir;

constexpr char kMinimal[] = "scenes/examples/minimal.toml";  // 2D sheet, default dt
constexpr char kTiny3d[] = "tests/tools/data/tiny_3d.toml";  // 3D, 12 x 8 x 8 cm, 1 cm cells
// One physics step of both scenes: the scene-format default dt (docs/scene-format.md) that
// minimal.toml keeps, and the dt tiny_3d.toml sets.
constexpr char kOneStep[] = "0.002";

std::string InputErrorOf(const std::vector<std::string>& args) {
  try {
    RunCommand(args);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(RenderCommand, MapAfterOneStepHasRequestedSizeAndMetadata) {
  const std::string out = TempDir("render_map") + "/map.png";
  ASSERT_EQ(RunCommand({"render", kMinimal, "--at", kOneStep, "--quantity", "potential",
                        "--width", "400", "--height", "300", "-o", out}),
            0);
  const render::DecodedPng png = render::ReadPng(out);
  EXPECT_EQ(png.image.width, 400);
  EXPECT_EQ(png.image.height, 300);
  EXPECT_EQ(png.metadata.at("quantity"), "phi");  // "potential" is the alias of phi
  EXPECT_EQ(png.metadata.at("time"), std::string(kOneStep) + " s");  // %.6g and the unit
}

TEST(RenderCommand, FieldQuantityAliasIsRecordedAsE) {
  const std::string out = TempDir("render_e") + "/e.png";
  ASSERT_EQ(RunCommand({"render", kMinimal, "--at", "0", "--quantity", "field", "--scale", "log",
                        "--arrows", "--width", "320", "--height", "240", "-o", out}),
            0);
  const render::DecodedPng png = render::ReadPng(out);
  EXPECT_EQ(png.metadata.at("quantity"), "E");
  EXPECT_EQ(png.metadata.at("time"), "0 s");
}

TEST(RenderCommand, ThreeDimensionalSliceWithIsolinesAndArrows) {
  const std::string out = TempDir("render_3d") + "/slice.png";
  ASSERT_EQ(RunCommand({"render", kTiny3d, "--at", kOneStep, "--slice", "y=0.01", "--quantity",
                        "J", "--isolines", "--arrows", "--width", "360", "--height", "270", "-o",
                        out}),
            0);
  const render::DecodedPng png = render::ReadPng(out);
  EXPECT_EQ(png.image.width, 360);
  EXPECT_EQ(png.image.height, 270);
  EXPECT_EQ(png.metadata.at("quantity"), "J");
}

TEST(RenderCommand, ObstacleDifferenceMapIsWritten) {
  const std::string out = TempDir("render_diff") + "/dphi.png";
  ASSERT_EQ(RunCommand({"render", kTiny3d, "--at", kOneStep, "--quantity", "dphi", "--width",
                        "300", "--height", "225", "-o", out}),
            0);
  EXPECT_EQ(render::ReadPng(out).metadata.at("quantity"), "dphi");
}

TEST(RenderCommand, DifferenceWithoutObstacleNamesQuantityOption) {
  const std::string out = TempDir("render_diff_none") + "/d.png";
  EXPECT_THAT(InputErrorOf({"render", kMinimal, "--at", "0", "--quantity", "dE", "-o", out}),
              HasSubstr("--quantity"));
}

TEST(RenderCommand, View3dWritesTheRequestedSize) {
  const std::string out = TempDir("render_view") + "/view.png";
  ASSERT_EQ(RunCommand({"render", kTiny3d, "--at", kOneStep, "--view3d", "--slice", "z=0",
                        "--width", "480", "--height", "360", "-o", out}),
            0);
  const render::DecodedPng png = render::ReadPng(out);
  EXPECT_EQ(png.image.width, 480);
  EXPECT_EQ(png.image.height, 360);
  EXPECT_EQ(png.metadata.at("quantity"), "phi");
}

TEST(RenderCommand, SliceOutsideTankNamesOptionAndRange) {
  const std::string out = TempDir("render_bad_slice") + "/m.png";
  const std::string e =
      InputErrorOf({"render", kTiny3d, "--at", kOneStep, "--slice", "z=0.9", "-o", out});
  EXPECT_THAT(e, HasSubstr("--slice"));
  EXPECT_THAT(e, HasSubstr("[-0.04, 0.04]"));  // tank z extent 0.08 m, centred at 0
}

TEST(RenderCommand, MalformedSliceNamesOption) {
  const std::string out = TempDir("render_bad_slice2") + "/m.png";
  EXPECT_THAT(InputErrorOf({"render", kTiny3d, "--at", "0", "--slice", "w=0", "-o", out}),
              HasSubstr("--slice"));
  EXPECT_THAT(InputErrorOf({"render", kTiny3d, "--at", "0", "--slice", "z=abc", "-o", out}),
              HasSubstr("--slice"));
  // A 2D scene has only its sheet.
  EXPECT_THAT(InputErrorOf({"render", kMinimal, "--at", "0", "--slice", "x=0", "-o", out}),
              HasSubstr("--slice"));
}

TEST(RenderCommand, UnknownQuantityNamesOptionAndValue) {
  const std::string out = TempDir("render_bad_q") + "/m.png";
  const std::string e =
      InputErrorOf({"render", kMinimal, "--at", kOneStep, "--quantity", "vorticity", "-o", out});
  EXPECT_THAT(e, HasSubstr("--quantity"));
  EXPECT_THAT(e, HasSubstr("vorticity"));
}

TEST(RenderCommand, UnknownScaleNamesOption) {
  const std::string out = TempDir("render_bad_scale") + "/m.png";
  EXPECT_THAT(InputErrorOf({"render", kMinimal, "--at", "0", "--scale", "cubic", "-o", out}),
              HasSubstr("--scale"));
}

TEST(RenderCommand, UnwritableOutputNamesOption) {
  const std::string out = TempDir("render_bad_out") + "/no/such/folder/m.png";
  EXPECT_THAT(InputErrorOf({"render", kMinimal, "--at", "0", "-o", out}),
              HasSubstr("-o/--output"));
}

TEST(RenderCommand, NegativeTimeNamesOption) {
  const std::string out = TempDir("render_bad_t") + "/m.png";
  EXPECT_THAT(InputErrorOf({"render", kMinimal, "--at", "-1", "-o", out}), HasSubstr("--at"));
}

// Colour of the bifurcation points (render::BifurcationPlotOptions default 0x08306b): blue
// clearly above red and green, unlike the white background and the grey/black frame and text.
bool IsPointColour(const render::Rgba8& p) { return p.b > p.r + 40 && p.b > p.g + 20; }

TEST(BifurcationCommand, PngShowsThePoints) {
  const std::string dir = TempDir("bif_png");
  ASSERT_EQ(RunCommand({"bifurcation", "--param", "alpha", "--from", "2.8", "--to", "4.0",
                        "--values", "100", "--keep", "50", "--transient", "200", "--png",
                        dir + "/b.png", "--png-width", "400", "--png-height", "300"}),
            0);
  const render::DecodedPng png = render::ReadPng(dir + "/b.png");
  ASSERT_EQ(png.image.width, 400);
  ASSERT_EQ(png.image.height, 300);
  const render::Rgba8 corner = png.image.At(0, 0);
  int points = 0, non_background = 0;
  for (int y = 0; y < png.image.height; ++y) {
    for (int x = 0; x < png.image.width; ++x) {
      const render::Rgba8 p = png.image.At(x, y);
      non_background += !(p == corner);
      points += IsPointColour(p);
    }
  }
  EXPECT_GT(non_background, 0);
  // 100 parameter values over the plot width: at least one point pixel per value.
  EXPECT_GE(points, 100);
}

TEST(BifurcationCommand, NeedsCsvOrPngOutput) {
  EXPECT_THAT(InputErrorOf({"bifurcation", "--values", "10"}), HasSubstr("--png"));
}

}  // namespace
}  // namespace shoal::tools
