#pragma once
/// In-place iterative radix-2 complex FFT (Cooley-Tukey, decimation in time), as small as a
/// microcontroller port would use: n log2 n / 2 butterflies of 10 flops, twiddles by
/// recurrence from one sin/cos per stage.

#include <complex>
#include <vector>

namespace shoal::osc::perception::internal {

/// X_k = sum_n x_n exp(-2 pi i k n / N). data.size() must be a power of two (checked).
void Fft(std::vector<std::complex<double>>& data);

}  // namespace shoal::osc::perception::internal
