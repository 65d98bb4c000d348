#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/atomic_file.h"

namespace shoal {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int Entries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

fs::path FreshDir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicFileWriter, FileAppearsOnlyWhenCommitted) {
  const fs::path dir = FreshDir("shoal_writer_commit");
  {
    AtomicFileWriter w(dir / "a.csv");
    for (int k = 0; k < 100000; ++k) w.Write("0123456789\n");  // crosses the buffer size
    EXPECT_FALSE(fs::exists(dir / "a.csv"));
    EXPECT_EQ(Entries(dir), 1);  // the temporary only
    w.Commit();
  }
  EXPECT_EQ(fs::file_size(dir / "a.csv"), 1100000u);
  EXPECT_EQ(Entries(dir), 1);
  fs::remove_all(dir);
}

TEST(AtomicFileWriter, UncommittedWriterLeavesNothingBehind) {
  const fs::path dir = FreshDir("shoal_writer_abandon");
  {
    AtomicFileWriter w(dir / "a.csv");
    w.Write("partial");
  }
  EXPECT_EQ(Entries(dir), 0);
  fs::remove_all(dir);
}

TEST(AtomicFileWriter, LinkPlantedAtTheTargetIsReplacedNotFollowed) {
  const fs::path dir = FreshDir("shoal_writer_link");
  const fs::path victim = dir / "victim";
  std::ofstream(victim) << "secret\n";
  fs::create_symlink(victim, dir / "a.csv");
  AtomicFileWriter w(dir / "a.csv");
  w.Write("new\n");
  w.Commit();
  EXPECT_EQ(Slurp(victim), "secret\n");
  EXPECT_FALSE(fs::is_symlink(dir / "a.csv"));
  EXPECT_EQ(Slurp(dir / "a.csv"), "new\n");
  fs::remove_all(dir);
}

TEST(AtomicFileWriter, TwoWritersOfOneNameUseDistinctTemporaries) {
  const fs::path dir = FreshDir("shoal_writer_two");
  AtomicFileWriter a(dir / "x");
  AtomicFileWriter b(dir / "x");
  EXPECT_EQ(Entries(dir), 2);
  a.Write("a");
  b.Write("b");
  a.Commit();
  b.Commit();
  EXPECT_EQ(Slurp(dir / "x"), "b");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace shoal
