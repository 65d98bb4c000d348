#include "oscillators/mirror_detector.h"

#include <cmath>

#include "oscillators/internal/validate.h"

namespace shoal::osc {

std::string_view ToString(MirrorVerdict verdict) {
  switch (verdict) {
    case MirrorVerdict::kPeriodTwo:
      return "period-2";
    case MirrorVerdict::kPeriodFour:
      return "period-4";
    case MirrorVerdict::kOther:
      return "other";
  }
  return "?";
}

void MirrorDetectorOptions::Validate(std::string_view where) const {
  internal::CheckPositive(where, "repeat_threshold", repeat_threshold);
  internal::CheckPositive(where, "period4_threshold", period4_threshold);
}

MirrorDetection DetectMirror(std::span<const double> series, const MirrorDetectorOptions& options) {
  options.Validate();
  if (series.size() < 8) {
    internal::Fail("mirror_detector", "series.size()", std::to_string(series.size()), ">= 8");
  }
  auto mean_diff = [&](size_t lag) {
    double s = 0.0;
    const size_t n = series.size() - 4;  // same number of terms for every lag
    for (size_t i = 0; i < n; ++i) s += std::fabs(series[i + lag] - series[i]);
    return s / static_cast<double>(n);
  };
  const double d1 = mean_diff(1), d2 = mean_diff(2), d4 = mean_diff(4);
  MirrorDetection r;
  if (!(d1 > 0.0)) return r;  // fixed point: neither
  r.d2_over_d1 = d2 / d1;
  r.d4_over_d1 = d4 / d1;
  if (r.d2_over_d1 < options.repeat_threshold) {
    r.verdict = MirrorVerdict::kPeriodTwo;
  } else if (r.d4_over_d1 < options.repeat_threshold && r.d2_over_d1 > options.period4_threshold) {
    r.verdict = MirrorVerdict::kPeriodFour;
  }
  return r;
}

}  // namespace shoal::osc
