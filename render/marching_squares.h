#pragma once
/// Isolines of a cell-centred 2D field by marching squares.

#include <array>
#include <vector>

#include "render/scalar_field.h"

namespace shoal::render {

/// A straight piece of an isoline, end points in world coordinates [m].
struct IsoSegment {
  std::array<double, 2> a, b;
};

/// The level-`level` isoline of `field`, piecewise linear on the lattice of cell centres
/// (linear interpolation along cell edges; saddles resolved by the average of the four
/// corners). Squares with a non-finite corner are skipped. Throws InputError for a malformed field.
std::vector<IsoSegment> Isolines(const ScalarField2D& field, double level);

}  // namespace shoal::render
