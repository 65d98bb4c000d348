#pragma once
/// Checks an assembled FaceSystem before an iterative solver takes it (PfmgSolver,
/// MultigridSolver): array sizes against the grid, and a usable ground tie.

#include "field/face_system.h"

namespace shoal::field::internal {

/// Throws InputError if an axis has < 1 cell, an array does not match the grid, or the ground
/// cell is outside the grid, inactive, or has g0 <= 0.
void CheckFaceSystem(const FaceSystem& s);

}  // namespace shoal::field::internal
