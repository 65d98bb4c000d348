#include "common/number_format.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace shoal {

// The shortest round-trip digits of std::to_chars, laid out as Python's repr does: positional
// notation for decimal exponents in [-4, 16), scientific otherwise ("0.0006", "1e-05", "2").
void AppendShortest(std::string* out, double v) {
  if (std::isnan(v)) {
    *out += "nan";
    return;
  }
  if (std::isinf(v)) {
    *out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  const std::string sci(buf, r.ptr);  // [-]d[.ddd]e[+-]XX
  const size_t e = sci.find('e');
  const int exponent = std::atoi(sci.c_str() + e + 1);
  const bool negative = sci[0] == '-';
  std::string digits;
  for (size_t k = negative ? 1 : 0; k < e; ++k) {
    if (sci[k] != '.') digits += sci[k];
  }
  if (negative) *out += '-';
  if (exponent < -4 || exponent >= 16) {
    *out += digits[0];
    if (digits.size() > 1) {
      *out += '.';
      out->append(digits, 1, std::string::npos);
    }
    *out += 'e';
    *out += exponent < 0 ? '-' : '+';
    const int a = std::abs(exponent);
    if (a < 10) *out += '0';
    *out += std::to_string(a);
    return;
  }
  if (exponent < 0) {
    *out += "0.";
    out->append(static_cast<size_t>(-exponent - 1), '0');
    *out += digits;
    return;
  }
  const size_t point = static_cast<size_t>(exponent) + 1;
  if (digits.size() <= point) {
    *out += digits;
    out->append(point - digits.size(), '0');
  } else {
    out->append(digits, 0, point);
    *out += '.';
    out->append(digits, point, std::string::npos);
  }
}

std::string FormatShortest(double v) {
  std::string s;
  AppendShortest(&s, v);
  return s;
}

}  // namespace shoal
