#include "render/animation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"

namespace shoal::render {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("shoal_anim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Animation, WritesNumberedFramesAndExplainsMissingFfmpeg) {
  const fs::path dir = TempDir("noff");
  AnimationWriter w(dir, "phi");
  for (int i = 0; i < 3; ++i) w.AddFrame(MakeImage(8, 6, {static_cast<uint8_t>(i * 80), 0, 0, 255}));
  const AnimationResult r = w.Finish(std::string(""));  // empty search path: no ffmpeg
  EXPECT_EQ(r.frames, 3);
  EXPECT_TRUE(fs::exists(dir / "phi_000001.png"));
  EXPECT_TRUE(fs::exists(dir / "phi_000003.png"));
  EXPECT_FALSE(r.mp4.has_value());
  EXPECT_THAT(r.message, HasSubstr("ffmpeg not found on PATH"));
  EXPECT_THAT(r.message, HasSubstr("Debian package ffmpeg"));
  fs::remove_all(dir);
}

TEST(Animation, RunsFfmpegFoundOnSearchPath) {
  // A stand-in ffmpeg that writes its last argument, so the spawn path is exercised without
  // the real encoder.
  const fs::path dir = TempDir("ff");
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  {
    std::ofstream s(bin / "ffmpeg");
    s << "#!/bin/sh\nfor a; do last=$a; done\necho fake > \"$last\"\n";
  }
  fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
  AnimationWriter w(dir, "movie", 10);
  w.AddFrame(MakeImage(8, 6));
  const AnimationResult r = w.Finish(bin.string());
  ASSERT_TRUE(r.mp4.has_value());
  EXPECT_EQ(*r.mp4, dir / "movie.mp4");
  EXPECT_TRUE(fs::exists(dir / "movie.mp4"));
  fs::remove_all(dir);
}

TEST(Animation, RejectsFramesOfDifferentSizeAndEmptySequences) {
  const fs::path dir = TempDir("bad");
  AnimationWriter w(dir, "x");
  EXPECT_THROW(w.Finish(std::string("")), InputError);
  w.AddFrame(MakeImage(8, 6));
  EXPECT_THROW(w.AddFrame(MakeImage(9, 6)), InputError);
  EXPECT_THROW(AnimationWriter(dir, "a/b"), InputError);
  fs::remove_all(dir);
}

TEST(Animation, FindOnPathSearchesEachDirectory) {
  EXPECT_TRUE(FindOnPath("sh", "/nonexistent:/bin:/usr/bin").has_value());
  EXPECT_FALSE(FindOnPath("sh", "/nonexistent").has_value());
}

}  // namespace
}  // namespace shoal::render
