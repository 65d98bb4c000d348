#include "common/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/error.h"

namespace shoal {
namespace {

namespace fs = std::filesystem;

TEST(WriteFileAtomic, WritesContentsAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "shoal_atomic_test";
  fs::remove_all(dir);
  const fs::path file = dir / "sub" / "a.txt";
  WriteFileAtomic(file, "hello\n");
  WriteFileAtomic(file, "replaced\n");
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "replaced\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir / "sub")) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, UnwritablePathNamesThePath) {
  try {
    WriteFileAtomic("/proc/shoal_cannot_write_here/x.txt", "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("/proc/shoal_cannot_write_here"));
  }
}

}  // namespace
}  // namespace shoal
