// The VTK image data of a solve, written and read back (field/vti_writer.h, vti_reader.h). An
// independent reader (VTK's own, through Python) checks the same files in tests/python.
#include "field/vti_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "field/vti_reader.h"
#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(WriteFieldsVti, WritesImageDataThatReadsBackExactly) {
  FieldSolver solver(testing::TankSpec({0.06, 0.04, 0.03}, 0.01, 0.05));
  solver.Update({testing::Sphere("rock", {0.03, 0.02, 0.015}, 0.008, 0.0)});
  const CellFields f = solver.ComputeFields(
      {testing::Pair("E", {0.012, 0.012, 0.012}, {0.048, 0.028, 0.018})}, Eigen::VectorXd::Ones(1));
  const auto dir = std::filesystem::temp_directory_path() / "shoal_vti_test";
  std::filesystem::remove_all(dir);
  const auto path = dir / "fields.vti";
  WriteFieldsVti(path, solver.model().grid, f, solver.map());
  const std::string xml = ReadAll(path);
  EXPECT_THAT(xml, HasSubstr("<VTKFile type=\"ImageData\""));
  EXPECT_THAT(xml, HasSubstr("WholeExtent=\"0 6 0 4 0 3\""));
  EXPECT_THAT(xml, HasSubstr("Spacing=\"0.01 0.01 0.01\""));
  const VtiImage img = ReadVti(path);
  EXPECT_EQ(img.nx, 6);
  EXPECT_EQ(img.ny, 4);
  EXPECT_EQ(img.nz, 3);
  EXPECT_EQ(img.spacing.x(), 0.01);
  const VtiCellArray* phi = img.Find("potential");
  ASSERT_NE(phi, nullptr);
  ASSERT_EQ(phi->values.size(), 72u);
  for (int c = 0; c < 72; ++c) EXPECT_EQ(phi->values[c], f.phi[c]);  // binary: exact
  const VtiCellArray* e = img.Find("field");
  ASSERT_NE(e, nullptr);
  ASSERT_EQ(e->components, 3);
  EXPECT_EQ(e->values[3 * 5 + 1], f.E(1, 5));
  const VtiCellArray* sigma = img.Find("conductivity");
  ASSERT_NE(sigma, nullptr);
  EXPECT_EQ(sigma->values[0], 0.05);
  const VtiCellArray* active = img.Find("active");
  ASSERT_NE(active, nullptr);
  for (int c = 0; c < 72; ++c) EXPECT_EQ(active->values[c], solver.map().system.active[c]);
  // Only the target is left in the directory (the temporary was renamed).
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(WriteVti, RejectsAnArrayOfTheWrongSize) {
  const Grid g = MakeTankGrid(Eigen::Vector3d::Zero(), {0.02, 0.02, 0.02}, 0.01, false);
  EXPECT_THROW(WriteVti("/tmp/shoal_bad.vti", g, {{"phi", 1, {1.0, 2.0}}}), InputError);
}

TEST(ReadVti, RefusesAFileItCannotReadNamingIt) {
  const auto path = std::filesystem::temp_directory_path() / "shoal_not_vti.vti";
  std::ofstream(path) << "<VTKFile type=\"PolyData\"></VTKFile>\n";
  try {
    ReadVti(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("shoal_not_vti.vti"));
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace shoal::field
