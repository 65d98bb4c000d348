#include "render/color_range.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "common/error.h"

namespace shoal::render {
namespace {

constexpr int kBinsPerDecade = 1000;
constexpr int kDecades = 12;
constexpr int kBins = kBinsPerDecade * kDecades + 1;  // the last bin: everything below

// Magnitudes binned by decades below the largest one (bin 0 holds the largest), with each
// bin's count and its smallest and largest member.
struct MagnitudeHistogram {
  std::vector<int64_t> count = std::vector<int64_t>(kBins, 0);
  std::vector<double> lo = std::vector<double>(kBins, std::numeric_limits<double>::infinity());
  std::vector<double> hi = std::vector<double>(kBins, 0.0);
  void Add(double a, double log_top) {
    const double d = (log_top - std::log10(a)) * kBinsPerDecade;
    const int b = d >= kBins - 1 ? kBins - 1 : std::max(0, static_cast<int>(d));
    ++count[static_cast<size_t>(b)];
    lo[static_cast<size_t>(b)] = std::min(lo[static_cast<size_t>(b)], a);
    hi[static_cast<size_t>(b)] = std::max(hi[static_cast<size_t>(b)], a);
  }
};

// PooledPercentile of the values times `sign` (+1 or -1; the result is in those units).
double SignedPercentile(const std::vector<std::span<const double>>& values, double percentile,
                        PercentileOf what, double sign) {
  SHOAL_CHECK(percentile >= 0 && percentile <= 100) << "percentile " << percentile;
  // Pass 1: how many values are ranked, and the largest magnitude (sets the bins).
  int64_t n = 0, zeros = 0;
  double top = 0.0;
  auto ranked = [&](double v) {
    return std::isfinite(v) && (what != PercentileOf::kPositive || v > 0);
  };
  for (const auto& span : values) {
    for (double v0 : span) {
      const double v = sign * v0;
      if (!ranked(v)) continue;
      ++n;
      top = std::max(top, std::fabs(v));
    }
  }
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  // Pass 2: histograms of the negative and positive sides (|v| for kMagnitude: positive side).
  MagnitudeHistogram neg, pos;
  const double log_top = top > 0 ? std::log10(top) : 0.0;
  for (const auto& span : values) {
    for (double v0 : span) {
      const double v = sign * v0;
      if (!ranked(v)) continue;
      if (v == 0) {
        ++zeros;
      } else if (v < 0 && what == PercentileOf::kValue) {
        neg.Add(-v, log_top);
      } else {
        pos.Add(std::fabs(v), log_top);
      }
    }
  }
  const int64_t k = std::max<int64_t>(
      1, static_cast<int64_t>(std::ceil(percentile / 100.0 * static_cast<double>(n))));
  // Walk up in value order: negatives from the most negative, zeros, positives from the smallest.
  // Each bin answers with its member nearest the top of the range it covers (a data value not
  // below the exact percentile).
  int64_t cum = 0;
  for (int b = 0; b < kBins; ++b) {
    cum += neg.count[static_cast<size_t>(b)];
    if (cum >= k) return -neg.lo[static_cast<size_t>(b)];
  }
  cum += zeros;
  if (cum >= k) return 0.0;
  for (int b = kBins - 1; b >= 0; --b) {
    cum += pos.count[static_cast<size_t>(b)];
    if (cum >= k) return pos.hi[static_cast<size_t>(b)];
  }
  return top;  // unreachable: cum reaches n >= k
}

}  // namespace

double PooledPercentile(const std::vector<std::span<const double>>& values, double percentile,
                        PercentileOf what) {
  return SignedPercentile(values, percentile, what, 1.0);
}

ColorScale CommonColorScale(const std::vector<std::span<const double>>& fields, Quantity quantity,
                            const CommonRangeOptions& o) {
  if (!(o.percentile > 0 && o.percentile <= 100)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "colour range percentile = %g; must be in (0, 100]",
                  o.percentile);
    throw InputError(buf);
  }
  if (o.decades < 1) {
    throw InputError("colour range decades = " + std::to_string(o.decades) + "; must be >= 1");
  }
  const QuantityInfo& q = Info(quantity);
  const ScaleKind kind = o.scale.value_or(q.default_scale);
  const bool symmetric = o.symmetric.value_or(q.is_signed);
  std::vector<double> ends;
  auto keep = [&](double v) {
    if (std::isfinite(v)) ends.push_back(v);
  };
  switch (kind) {
    case ScaleKind::kSymLog:
      keep(PooledPercentile(fields, o.percentile, PercentileOf::kMagnitude));
      break;
    case ScaleKind::kLog:
      keep(PooledPercentile(fields, o.percentile, PercentileOf::kPositive));
      break;
    case ScaleKind::kLinear:
      if (symmetric) {
        keep(PooledPercentile(fields, o.percentile, PercentileOf::kMagnitude));
      } else {
        // The low end: the same percentile from below (of -v), so that 100 gives the minimum.
        keep(-SignedPercentile(fields, o.percentile, PercentileOf::kValue, -1.0));
        keep(PooledPercentile(fields, o.percentile, PercentileOf::kValue));
      }
      break;
  }
  return ColorScale::Fit(kind, ends, symmetric, o.decades);
}

ColorScale CommonMapColorScale(const std::vector<const ScalarField2D*>& maps, Quantity quantity,
                            const CommonRangeOptions& o) {
  std::vector<std::span<const double>> spans;
  for (const ScalarField2D* m : maps) {
    if (m != nullptr) spans.emplace_back(m->values);
  }
  return CommonColorScale(spans, quantity, o);
}

}  // namespace shoal::render
