#include "oscillators/calibration.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "common/error.h"
#include "oscillators/internal/validate.h"
#include "oscillators/status.h"

namespace shoal::osc {

void K1CalibrationOptions::Validate(std::string_view where) const {
  internal::CheckIntRange(where, "transient", transient, 0, INT64_MAX);
  internal::CheckIntRange(where, "steps", steps, 1, INT64_MAX);
  internal::CheckNonNegative(where, "min_abs_emitted", min_abs_emitted);
}

K1Compensation K1Calibration::Compensation(bool limit_working_region) const {
  K1Compensation c;
  c.strategy = K1Strategy::kSignDependent;
  c.k1_positive = k1_positive;
  c.k1_negative = k1_negative;
  if (limit_working_region && emitted_min < emitted_max) {
    c.working_lo = emitted_min;
    c.working_hi = emitted_max;
  }
  return c;
}

K1Calibration FitK1(std::span<const double> emitted, std::span<const double> received,
                    double min_abs_emitted) {
  if (emitted.size() != received.size()) {
    internal::Fail("k1_fit", "received.size()", fmt::format("{}", received.size()),
                   fmt::format("emitted.size() = {}", emitted.size()));
  }
  // Least squares of xi^w = k1 xi^o per sign: k1 = sum(w o) / sum(o^2).
  double wo[2] = {0.0, 0.0}, oo[2] = {0.0, 0.0};
  K1Calibration c;
  bool any = false;
  for (size_t i = 0; i < emitted.size(); ++i) {
    const double o = emitted[i], w = received[i];
    if (!std::isfinite(o) || !std::isfinite(w) || std::fabs(o) <= min_abs_emitted) continue;
    const int s = o > 0.0 ? 0 : 1;
    wo[s] += w * o;
    oo[s] += o * o;
    (s == 0 ? c.samples_positive : c.samples_negative)++;
    c.emitted_min = any ? std::min(c.emitted_min, o) : o;
    c.emitted_max = any ? std::max(c.emitted_max, o) : o;
    any = true;
  }
  if (!any) internal::Fail("k1_fit", "samples", "0 usable", ">= 1 with |emitted| > min_abs_emitted");
  c.k1_positive = c.samples_positive > 0 ? wo[0] / oo[0] : wo[1] / oo[1];
  c.k1_negative = c.samples_negative > 0 ? wo[1] / oo[1] : wo[0] / oo[0];
  double r2 = 0.0;
  int64_t count = 0;
  for (size_t i = 0; i < emitted.size(); ++i) {
    const double o = emitted[i], w = received[i];
    if (!std::isfinite(o) || !std::isfinite(w) || std::fabs(o) <= min_abs_emitted) continue;
    const double e = w - (o > 0.0 ? c.k1_positive : c.k1_negative) * o;
    r2 += e * e;
    ++count;
  }
  c.residual_rms = std::sqrt(r2 / static_cast<double>(count));
  return c;
}

namespace {
// Runs the lone device with k2 = 0 and appends (emitted, received) pairs.
void Collect(const DeviceSpec& device, double x0, const SelfResponse& response,
             const K1CalibrationOptions& o, std::vector<double>& emitted,
             std::vector<double>& received) {
  double x = x0;
  for (int64_t n = 0; n < o.transient + o.steps; ++n) {
    const double e = DeviceEmission(device, x);
    if (!(std::fabs(e) <= kDefaultDivergenceThreshold)) {
      throw NumericalError(fmt::format(
          "k1 calibration: the lone device diverged at step {} (alpha = {}, x0 = {}); start "
          "closer to its long-term orbit",
          n + 1, device.alpha, x0));
    }
    if (n >= o.transient) {
      emitted.push_back(e);
      received.push_back(response(e));
    }
    x = e;  // k2 = 0 during calibration: x_{n+1} = f(x_n) = xi^o_n
  }
}
}  // namespace

K1Calibration CalibrateK1(const DeviceSpec& device, double x0, const SelfResponse& self_response,
                          const K1CalibrationOptions& options) {
  device.Validate();
  options.Validate();
  internal::CheckFinite("k1_calibration", "x0", x0);
  if (!self_response) internal::Fail("k1_calibration", "self_response", "empty", "a callable");
  std::vector<double> e, w;
  Collect(device, x0, self_response, options, e, w);
  return FitK1(e, w, options.min_abs_emitted);
}

K1Compensation CalibrateK1Table(const DeviceSpec& device, std::span<const double> alphas, double x0,
                                const SelfResponse& self_response, int bins,
                                const K1CalibrationOptions& options) {
  device.Validate();
  options.Validate();
  internal::CheckIntRange("k1_table", "bins", bins, 1, 1000000);
  if (alphas.empty()) internal::Fail("k1_table", "alphas.size()", "0", ">= 1");
  if (!self_response) internal::Fail("k1_table", "self_response", "empty", "a callable");
  std::vector<double> e, w;
  for (size_t i = 0; i < alphas.size(); ++i) {
    internal::CheckFinite("k1_table", fmt::format("alphas[{}]", i), alphas[i]);
    DeviceSpec d = device;
    d.alpha = alphas[i];
    Collect(d, x0, self_response, options, e, w);
  }
  const auto [lo_it, hi_it] = std::minmax_element(e.begin(), e.end());
  const double lo = *lo_it, hi = *hi_it;
  const double width = hi > lo ? (hi - lo) / bins : 1.0;
  std::vector<double> sum_e(static_cast<size_t>(bins)), sum_wo(static_cast<size_t>(bins)),
      sum_oo(static_cast<size_t>(bins));
  std::vector<int64_t> count(static_cast<size_t>(bins));
  for (size_t i = 0; i < e.size(); ++i) {
    if (std::fabs(e[i]) <= options.min_abs_emitted) continue;
    const size_t b = std::min(static_cast<size_t>((e[i] - lo) / width), static_cast<size_t>(bins - 1));
    sum_e[b] += e[i];
    sum_wo[b] += w[i] * e[i];
    sum_oo[b] += e[i] * e[i];
    ++count[b];
  }
  K1Compensation c;
  c.strategy = K1Strategy::kLookupTable;
  for (size_t b = 0; b < static_cast<size_t>(bins); ++b) {
    if (count[b] == 0) continue;
    const double node = sum_e[b] / static_cast<double>(count[b]);
    if (!c.table_emitted.empty() && !(node > c.table_emitted.back())) continue;
    c.table_emitted.push_back(node);
    c.table_k1.push_back(sum_wo[b] / sum_oo[b]);
  }
  if (c.table_emitted.empty()) internal::Fail("k1_table", "samples", "0 usable", ">= 1");
  return c;
}

}  // namespace shoal::osc
