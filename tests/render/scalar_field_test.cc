#include "render/scalar_field.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"

namespace shoal::render {
namespace {

using ::testing::HasSubstr;

// f(x, y, z) = 1 + 2x - 3y + 5z sampled at cell centres of a 10 x 8 x 6 grid (1 x 0.5 x 0.3 m).
ScalarField3D LinearField() {
  ScalarField3D f{10, 8, 6, 0.0, 0.0, 0.0, 0.1, 0.0625, 0.05, {}};
  f.values.resize(10 * 8 * 6);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 10; ++i) {
        const double x = (i + 0.5) * 0.1, y = (j + 0.5) * 0.0625, z = (k + 0.5) * 0.05;
        f.values[static_cast<size_t>(i + 10 * (j + 8 * k))] = 1 + 2 * x - 3 * y + 5 * z;
      }
  return f;
}

constexpr double kTol = 1e-12;  // linear interpolation is exact for a linear field

TEST(ExtractSlice, InterpolatesLinearFieldExactlyBetweenLayers) {
  const ScalarField3D f = LinearField();
  const double z = 0.137;  // between centres 0.125 and 0.175
  const ScalarField2D s = ExtractSlice(f, SliceAxis::kZ, z);
  ASSERT_EQ(s.nx, 10);
  ASSERT_EQ(s.ny, 8);
  EXPECT_EQ(s.u_label, "x");
  EXPECT_EQ(s.v_label, "y");
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i)
      EXPECT_NEAR(s.at(i, j), 1 + 2 * (i + 0.5) * 0.1 - 3 * (j + 0.5) * 0.0625 + 5 * z, kTol);
}

TEST(ExtractSlice, XSliceUsesYAndZAsPlaneAxes) {
  const ScalarField3D f = LinearField();
  const ScalarField2D s = ExtractSlice(f, SliceAxis::kX, 0.55);  // exactly on centre layer 5
  ASSERT_EQ(s.nx, 8);
  ASSERT_EQ(s.ny, 6);
  EXPECT_EQ(s.u_label, "y");
  EXPECT_EQ(s.v_label, "z");
  EXPECT_NEAR(s.at(3, 2), 1 + 2 * 0.55 - 3 * 3.5 * 0.0625 + 5 * 2.5 * 0.05, kTol);
}

TEST(ExtractSlice, PlaneOutsideTankIsRejectedWithRange) {
  const ScalarField3D f = LinearField();
  try {
    ExtractSlice(f, SliceAxis::kZ, 0.45);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("slice z = 0.45 m is outside the tank"));
    EXPECT_THAT(e.what(), HasSubstr("[0, 0.3] m"));
  }
  EXPECT_THROW(ExtractSlice(f, SliceAxis::kX, -0.01), InputError);
}

TEST(ExtractSlice, MalformedFieldIsRejected) {
  ScalarField3D f = LinearField();
  f.values.pop_back();
  EXPECT_THROW(ExtractSlice(f, SliceAxis::kZ, 0.1), InputError);
}

TEST(NegativeGradient, IsExactForLinearPotential) {
  const ScalarField2D s = ExtractSlice(LinearField(), SliceAxis::kZ, 0.1);
  const VectorField2D e = NegativeGradient(s);
  for (size_t i = 0; i < e.u.size(); ++i) {
    EXPECT_NEAR(e.u[i], -2.0, 1e-9);
    EXPECT_NEAR(e.v[i], 3.0, 1e-9);
  }
  const ScalarField2D m = Magnitude(e);
  EXPECT_NEAR(m.values[7], std::sqrt(13.0), 1e-9);
}

TEST(Difference, SubtractsCellByCellAndRejectsOtherGrids) {
  const ScalarField2D a = ExtractSlice(LinearField(), SliceAxis::kZ, 0.2);
  const ScalarField2D b = ExtractSlice(LinearField(), SliceAxis::kZ, 0.1);
  const ScalarField2D d = Difference(a, b);
  for (double v : d.values) EXPECT_NEAR(v, 5 * 0.1, 1e-12);
  const ScalarField2D c = ExtractSlice(LinearField(), SliceAxis::kX, 0.5);
  EXPECT_THROW(Difference(a, c), InputError);
}

}  // namespace
}  // namespace shoal::render
