#include "render/ticks.h"

#include <cmath>
#include <cstdio>

#include "common/error.h"

namespace shoal::render {

double NiceStep(double lo, double hi, int target) {
  SHOAL_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo < hi && target >= 1)
      << "lo=" << lo << " hi=" << hi << " target=" << target;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;  // in [1, 10)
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
  return nice * mag;
}

std::vector<double> LinearTicks(double lo, double hi, int target) {
  const double step = NiceStep(lo, hi, target);
  const double slack = 1e-9 * (hi - lo);
  std::vector<double> ticks;
  for (double k = std::ceil((lo - slack) / step); k * step <= hi + slack; k += 1.0) {
    double v = k * step;
    if (std::fabs(v) < 1e-12 * step) v = 0.0;  // avoid "-0"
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
      if (decimals > 6) decimals = 6;
      std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
    } else {
      std::snprintf(buf, sizeof(buf), "%.3g", value);  // log-type ticks: significant digits
    }
    std::string s = buf;
    if (s[0] == '-') s = "−" + s.substr(1);  // typographic minus
    return s;
  }
  const int e = static_cast<int>(std::floor(std::log10(a) + 1e-9));
  const double m = value / std::pow(10.0, e);
  std::string mant;
  if (std::fabs(std::fabs(m) - 1.0) < 1e-6) {
    mant = m < 0 ? "−" : "";
    return mant + "10" + Superscript(e);
  }
  std::snprintf(buf, sizeof(buf), "%.3g", std::fabs(m));
  mant = std::string(m < 0 ? "−" : "") + buf;
  return mant + "×10" + Superscript(e);
}

}  // namespace shoal::render
