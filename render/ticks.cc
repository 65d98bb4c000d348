#include "render/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"

namespace shoal::render {

double NiceStep(double lo, double hi, int target) {
  SHOAL_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo < hi && target >= 1)
      << "lo=" << lo << " hi=" << hi << " target=" << target;
  double mag, r;  // raw step = r * mag with r in [1, 10)
  const double span = hi - lo;
  if (std::isfinite(span)) {
    const double raw = span / target;
    mag = std::pow(10.0, std::floor(std::log10(raw)));
    r = raw / mag;
  } else {
    // hi - lo overflows (a span beyond 1.8e308); half of it does not.
    const double raw_half = (0.5 * hi - 0.5 * lo) / target;
    mag = std::pow(10.0, std::floor(std::log10(raw_half) + std::log10(2.0)));
    r = 2.0 * (raw_half / mag);
  }
  double nice;
  if (r < 1.5) {
    nice = 1;
  } else if (r < 3.5) {
    nice = 2;
  } else if (r < 7.5) {
    nice = 5;
  } else {
    nice = 10;
  }
  const double step = nice * mag;
  // A step beyond the largest double (spans near 1e308): the largest power of ten there is.
  return std::isfinite(step) ? step : 1e308;
}

std::vector<double> LinearTicks(double lo, double hi, int target) {
  const double step = NiceStep(lo, hi, target);
  // In units of the step (lo / step and hi / step are finite for any finite range).
  const double slack = 1e-9 * (0.5 * hi / step - 0.5 * lo / step) * 2.0;
  const double k0 = std::ceil(lo / step - slack), k1 = std::floor(hi / step + slack);
  std::vector<double> ticks;
  // The count bound ends the loop where k + 1 == k (|lo / step| > 2^53: ranges of a few ulp).
  for (int i = 0; k0 + i <= k1 && i <= 10000; ++i) {
    double v = (k0 + i) * step;
    if (std::fabs(v) < 1e-12 * step) v = 0.0;  // avoid "-0"
    if (!std::isfinite(v) || (!ticks.empty() && v <= ticks.back())) break;
    ticks.push_back(v);
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi, int min_decades) {
  SHOAL_CHECK(lo > 0 && lo < hi) << "lo=" << lo << " hi=" << hi;
  const double slack = 1e-9;
  const int k0 = static_cast<int>(std::ceil(std::log10(lo) - slack));
  const int k1 = static_cast<int>(std::floor(std::log10(hi) + slack));
  std::vector<double> ticks;
  const bool fine = (k1 - k0) < min_decades;
  for (int k = k0 - 1; k <= k1; ++k) {
    const double d = std::pow(10.0, k);
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !fine) continue;
      const double v = m * d;
      if (v >= lo * (1 - slack) && v <= hi * (1 + slack)) ticks.push_back(v);
    }
  }
  return ticks;
}

std::string Superscript(int n) {
  static const char* kDigits[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = n < 0 ? "⁻" : "";
  const std::string digits = std::to_string(n < 0 ? -n : n);
  for (char c : digits) s += kDigits[c - '0'];
  return s;
}

std::string FormatTick(double value, double step) {
  const double a = std::fabs(value);
  char buf[64];
  if (a == 0.0 || (a >= 1e-3 && a < 1e5)) {
    if (step > 0) {
      int decimals = 0;
      if (step < 1) decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
      if (decimals > 12) decimals = 12;
      std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
    } else {
      std::snprintf(buf, sizeof(buf), "%.3g", value);  // log-type ticks: significant digits
    }
    std::string s = buf;
    if (s[0] == '-') s = "−" + s.substr(1);  // typographic minus
    return s;
  }
  const int e = static_cast<int>(std::floor(std::log10(a) + 1e-9));
  // Mantissa digits: 3, or as many as it takes to tell ticks `step` apart.
  int digits = 3;
  if (step > 0 && std::isfinite(step)) {
    const int es = static_cast<int>(std::floor(std::log10(step) + 1e-9));
    digits = std::clamp(e - es + 1, 3, 15);
  }
  const double m = value / std::pow(10.0, e);
  std::snprintf(buf, sizeof(buf), "%.*g", digits, std::fabs(m));
  const std::string sign = m < 0 ? "−" : "";
  if (std::string(buf) == "1") return sign + "10" + Superscript(e);
  if (std::string(buf) == "10") return sign + "10" + Superscript(e + 1);
  return sign + buf + "×10" + Superscript(e);
}

}  // namespace shoal::render
