#pragma once
/// The warm start of iterative solvers after a body moved: cells that turned from insulator
/// to water carry no useful guess (0 V from inside the body). Without a fill, a body moving
/// by one cell leaves a sheet of 0 V cells in the warm start and PCG gains little from it.

#include <cstdint>
#include <vector>

namespace shoal::field::internal {

/// Sets each cell of `newly_active` in `values` (one entry per cell of the nx x ny x nz grid)
/// to the mean of its face neighbours that are active and already have a value; up to four
/// sweeps reach cells deeper in a vacated region. `pending` is scratch (resized here).
void FillNewlyActiveGuess(int nx, int ny, int nz, const std::vector<uint8_t>& active,
                          const std::vector<int>& newly_active, double* values,
                          std::vector<uint8_t>* pending);

}  // namespace shoal::field::internal
