#pragma once
/// Render's own plain field containers (callers convert from field/ arrays), the slice
/// extraction from a 3D cell-centred array, and small field helpers.

#include <string>
#include <vector>

namespace shoal::render {

/// A cell-centred scalar array on a uniform 2D grid. Cell (i, j) covers
/// [x0 + i dx, x0 + (i+1) dx] x [y0 + j dy, y0 + (j+1) dy] [m]; its value is values[i + nx j].
/// Non-finite values mark cells without data (drawn in the mask colour, skipped by isolines).
struct ScalarField2D {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0;  ///< lower-left corner of the grid [m]
  double dx = 0, dy = 0;  ///< cell sizes [m]
  std::vector<double> values;
  std::string u_label = "x";  ///< name of the horizontal world axis ("x", "y", "z")
  std::string v_label = "y";  ///< name of the vertical world axis

  double x1() const { return x0 + nx * dx; }  ///< right edge [m]
  double y1() const { return y0 + ny * dy; }  ///< top edge [m]
  double at(int i, int j) const { return values[static_cast<size_t>(i) + static_cast<size_t>(nx) * static_cast<size_t>(j)]; }
  double& at(int i, int j) { return values[static_cast<size_t>(i) + static_cast<size_t>(nx) * static_cast<size_t>(j)]; }
};

/// A 2D vector field on the same kind of grid (e.g. E in the slice plane) [unit of the field].
struct VectorField2D {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, dx = 0, dy = 0;
  std::vector<double> u, v;  ///< components along the horizontal / vertical axis, i + nx j
};

/// A cell-centred scalar array on a uniform 3D grid: cell (i, j, k) has its centre at
/// (x0 + (i+1/2) dx, y0 + (j+1/2) dy, z0 + (k+1/2) dz) and value values[i + nx (j + ny k)].
struct ScalarField3D {
  int nx = 0, ny = 0, nz = 0;
  double x0 = 0, y0 = 0, z0 = 0;  ///< lower corner of the grid (the tank) [m]
  double dx = 0, dy = 0, dz = 0;  ///< cell sizes [m]
  std::vector<double> values;
};

/// The world axis normal to a slice.
enum class SliceAxis { kX, kY, kZ };

/// "x" / "y" / "z".
std::string ToString(SliceAxis axis);
/// Parses "x", "y" or "z"; throws InputError listing the allowed names.
SliceAxis ParseSliceAxis(const std::string& name);

/// Throws InputError naming `what` when sizes disagree, nx/ny < 2, or dx/dy are not > 0.
void ValidateField(const ScalarField2D& field, const std::string& what = "field");
/// Same for a 3D field (each n >= 2).
void ValidateField(const ScalarField3D& field, const std::string& what = "field");

/// The axis-aligned plane `axis` = `coordinate` [m] through a 3D field, as a 2D field on the
/// two remaining axes (normal z -> (x, y); y -> (x, z); x -> (y, z)), linearly interpolated
/// between the two nearest cell-centre layers (constant in the outer half cells). Throws
/// InputError when the plane lies outside the grid, naming the axis, value and allowed range.
ScalarField2D ExtractSlice(const ScalarField3D& field, SliceAxis axis, double coordinate);

/// a - b cell by cell (e.g. phi with obstacle minus phi without). Throws InputError when the
/// grids differ.
ScalarField2D Difference(const ScalarField2D& a, const ScalarField2D& b);

/// -grad(phi) by central differences (one-sided at the border): the in-plane electric field
/// [V/m] of a potential slice [V]. Cells with a non-finite neighbour get non-finite components.
VectorField2D NegativeGradient(const ScalarField2D& phi);

/// Pointwise Euclidean norm of a vector field as a scalar field.
ScalarField2D Magnitude(const VectorField2D& field);

}  // namespace shoal::render
