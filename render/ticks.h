#pragma once
/// Axis ticks at round values (1-2-5 steps, decades) and their labels.

#include <string>
#include <vector>

namespace shoal::render {

/// The round step (1, 2 or 5 times a power of ten) that splits [lo, hi] into about
/// `target` intervals. Requires lo < hi (finite) and target >= 1.
double NiceStep(double lo, double hi, int target);

/// Multiples of NiceStep(lo, hi, target) inside [lo, hi] (inclusive, with a 1e-9 relative
/// slack so that end points that are round values are kept).
std::vector<double> LinearTicks(double lo, double hi, int target);

/// Ticks of a log axis over [lo, hi] (0 < lo < hi): the decades 10^k inside the range; when
/// fewer than `min_decades` + 1 decades fall inside, also 2 and 5 times each decade.
std::vector<double> LogTicks(double lo, double hi, int min_decades = 2);

/// Label of a tick value: when 1e-3 <= |v| < 1e5 (or v = 0), fixed notation with as many
/// decimals as `step` needs (at most 12; step <= 0: up to 3 significant digits, for log
/// ticks); otherwise "2×10⁻⁴" with Unicode superscripts and a mantissa of 3 significant
/// digits, or as many (up to 15) as it takes to tell values `step` apart. Negative values use
/// the typographic minus "−".
std::string FormatTick(double value, double step);

/// Unicode superscript digits and minus sign for an integer, e.g. -4 -> "⁻⁴".
std::string Superscript(int n);

}  // namespace shoal::render
