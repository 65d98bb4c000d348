#include "oscillators/perception/internal/fft.h"

#include <cmath>
#include <utility>

#include "common/error.h"

namespace shoal::osc::perception::internal {

void Fft(std::vector<std::complex<double>>& a) {
  const size_t n = a.size();
  SHOAL_CHECK(n > 0 && (n & (n - 1)) == 0) << "FFT size " << n << " is not a power of two";
  // Bit-reversal permutation.
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * M_PI / static_cast<double>(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= step;
      }
    }
  }
}

}  // namespace shoal::osc::perception::internal
