#pragma once
/// Mapping of map values x to 12-bit DAC codes and drive voltages (Sec. III).
///
/// code = round(x k_DAC) clamped to [-(2^(bits-1) - 1), 2^(bits-1) - 1] (+-2047 for 12 bit);
/// the paper's condition |x| k_DAC < 2048 (for the largest positive and negative x of the orbit)
/// guarantees no clamping. The code drives a differential pair of 0..5 V outputs, i.e. a
/// relative voltage V = code / 2^(bits-1) * full_scale (+-5 V). Example (paper, fig:timeOsciDiagram):
/// alpha = 3.1, x = 0.08714, -0.11940, k_DAC = 2000*6 = 12000 -> codes 1046, -1433 -> +2.55 V,
/// -3.50 V under this linear mapping. (The paper's measured "-4.7 V ... +4.4 V" of Part 1 has a
/// ratio 0.94 that no linear mapping of these two values (ratio 0.73) gives; it reflects the
/// analog chain, not the code mapping.)

#include <span>
#include <string_view>

namespace shoal::osc {

/// A DAC code mapping.
struct DacMapping {
  double k_dac = 12000.0;           ///< codes per unit x, > 0
  int bits = 12;                    ///< 2..24
  double full_scale_voltage = 5.0;  ///< [V] at code 2^(bits-1), > 0
  /// Largest code magnitude, 2^(bits-1) - 1.
  int max_code() const { return (1 << (bits - 1)) - 1; }
  /// round(x k_dac) clamped to +-max_code().
  int Code(double x) const;
  /// Drive voltage [V] of a code.
  double Voltage(int code) const;
  /// x represented by the code of x: Code(x) / k_dac.
  double Quantise(double x) const;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "dac") const;
};

/// The largest k_DAC with |x| k_DAC <= headroom * (2^(bits-1) - 1) for every x of `orbit`
/// (so |x| k_DAC < 2^(bits-1) holds). Throws shoal::InputError if the orbit is empty, all zero,
/// non-finite, or headroom is not in (0, 1].
double KDacForOrbit(std::span<const double> orbit, int bits = 12, double headroom = 1.0);

}  // namespace shoal::osc
