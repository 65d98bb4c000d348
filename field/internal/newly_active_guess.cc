#include "field/internal/newly_active_guess.h"

namespace shoal::field::internal {

void FillNewlyActiveGuess(int nx, int ny, int nz, const std::vector<uint8_t>& active,
                          const std::vector<int>& newly_active, double* values,
                          std::vector<uint8_t>* pending) {
  if (newly_active.empty()) return;
  pending->assign(active.size(), 0);
  std::vector<uint8_t>& unfilled = *pending;
  for (int c : newly_active) unfilled[c] = 1;
  const int offsets[6] = {-1, 1, -nx, nx, -nx * ny, nx * ny};
  const int size[3] = {nx, ny, nz};
  for (int sweep = 0; sweep < 4; ++sweep) {
    bool any_left = false;
    for (int c : newly_active) {
      if (!unfilled[c]) continue;
      const int ijk[3] = {c % nx, (c / nx) % ny, c / (nx * ny)};
      double sum = 0;
      int count = 0;
      for (int e = 0; e < 6; ++e) {
        const int d = e / 2, step = e % 2 ? 1 : -1;
        if (ijk[d] + step < 0 || ijk[d] + step >= size[d]) continue;
        const int nb = c + offsets[e];
        if (!active[nb] || unfilled[nb]) continue;
        sum += values[nb];
        ++count;
      }
      if (count > 0) {
        values[c] = sum / count;
        unfilled[c] = 0;
      } else {
        any_left = true;
      }
    }
    if (!any_left) break;
  }
}

}  // namespace shoal::field::internal
