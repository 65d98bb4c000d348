#include "field/vti_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The values of the DataArray named `name`, parsed back from the ASCII file.
std::vector<double> ArrayValues(const std::string& xml, const std::string& name) {
  const std::regex re("Name=\"" + name + "\"[^>]*>([^<]*)</DataArray>");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) return {};
  std::stringstream s(m[1].str());
  std::vector<double> v;
  double x;
  while (s >> x) v.push_back(x);
  return v;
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
  const std::vector<double> phi = ArrayValues(xml, "phi");
  ASSERT_EQ(phi.size(), 72u);
  for (int c = 0; c < 72; ++c) EXPECT_EQ(phi[c], f.phi[c]);  // %.17g round-trips exactly
  const std::vector<double> e = ArrayValues(xml, "E");
  ASSERT_EQ(e.size(), 216u);
  EXPECT_EQ(e[3 * 5 + 1], f.E(1, 5));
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

}  // namespace
}  // namespace shoal::field
