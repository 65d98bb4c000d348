#pragma once
/// The smooth-motion measure of tests/field/smooth_motion_test.cc and moving_box_test.cc: for a
/// receiver voltage sampled along a motion in equal steps, max |second difference| over mean
/// |first difference|. A smooth response stays well below 1; a jump when the body crosses a
/// cell boundary puts one large second difference in (staircase rasterisation: about 6).

#include <algorithm>
#include <cmath>
#include <vector>

namespace shoal::field::testing {

struct Roughness {
  double max_d2 = 0, mean_d1 = 0;
  double ratio() const { return max_d2 / mean_d1; }
};

inline Roughness Measure(const std::vector<double>& v) {
  Roughness r;
  for (size_t k = 0; k + 1 < v.size(); ++k) r.mean_d1 += std::abs(v[k + 1] - v[k]);
  r.mean_d1 /= v.size() - 1;
  for (size_t k = 0; k + 2 < v.size(); ++k) {
    r.max_d2 = std::max(r.max_d2, std::abs(v[k + 2] - 2 * v[k + 1] + v[k]));
  }
  return r;
}

}  // namespace shoal::field::testing
