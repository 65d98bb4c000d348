#include "oscillators/period.h"

#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"
#include "oscillators/lyapunov.h"

namespace shoal::osc {

std::string_view ToString(OrbitKind kind) {
  switch (kind) {
    case OrbitKind::kFixedPoint:
      return "fixed-point";
    case OrbitKind::kPeriodic:
      return "periodic";
    case OrbitKind::kQuasiPeriodic:
      return "quasi-periodic";
    case OrbitKind::kChaotic:
      return "chaotic";
    case OrbitKind::kAperiodic:
      return "aperiodic";
    case OrbitKind::kDiverged:
      return "diverged";
  }
  return "?";
}

void PeriodOptions::Validate(std::string_view where) const {
  internal::CheckIntRange(where, "max_period", max_period, 1, 1 << 20);
  internal::CheckIntRange(where, "transient", transient, 0, INT64_MAX);
  internal::CheckIntRange(where, "window", window, 2 * static_cast<int64_t>(max_period), INT64_MAX);
  internal::CheckNonNegative(where, "abs_tolerance", abs_tolerance);
  internal::CheckNonNegative(where, "rel_tolerance", rel_tolerance);
  internal::CheckNonNegative(where, "chaos_threshold", chaos_threshold);
  internal::CheckIntRange(where, "lyapunov_steps", lyapunov_steps, 1, INT64_MAX);
}

int DetectPeriod(std::span<const double> series, const PeriodOptions& options) {
  const size_t n = series.size();
  double scale = 0.0;
  for (double v : series) scale = std::max(scale, std::fabs(v));
  const double tol = options.abs_tolerance + options.rel_tolerance * scale;
  const size_t pmax = std::min(static_cast<size_t>(options.max_period), n / 2);
  for (size_t p = 1; p <= pmax; ++p) {
    bool ok = true;
    for (size_t i = 0; i + p < n && ok; ++i) ok = std::fabs(series[i + p] - series[i]) <= tol;
    if (ok) return static_cast<int>(p);
  }
  return 0;
}

int DetectPeriod(const Eigen::MatrixXd& series, const PeriodOptions& options) {
  const Eigen::Index n = series.rows();
  const double scale = series.size() > 0 ? series.cwiseAbs().maxCoeff() : 0.0;
  const double tol = options.abs_tolerance + options.rel_tolerance * scale;
  const Eigen::Index pmax = std::min<Eigen::Index>(options.max_period, n / 2);
  for (Eigen::Index p = 1; p <= pmax; ++p) {
    bool ok = true;
    for (Eigen::Index i = 0; i + p < n && ok; ++i) {
      ok = (series.row(i + p) - series.row(i)).cwiseAbs().maxCoeff() <= tol;
    }
    if (ok) return static_cast<int>(p);
  }
  return 0;
}

namespace {
OrbitClass FromPeriod(int p, const PeriodOptions& options, std::optional<double> lyapunov) {
  OrbitClass c;
  c.lyapunov = lyapunov;
  if (p == 1) {
    c.kind = OrbitKind::kFixedPoint;
    c.period = 1;
  } else if (p > 1) {
    c.kind = OrbitKind::kPeriodic;
    c.period = p;
  } else if (lyapunov.has_value()) {
    if (*lyapunov > options.chaos_threshold) {
      c.kind = OrbitKind::kChaotic;
    } else if (*lyapunov >= -options.chaos_threshold) {
      c.kind = OrbitKind::kQuasiPeriodic;
    } else {
      c.kind = OrbitKind::kAperiodic;
    }
  } else {
    c.kind = OrbitKind::kAperiodic;
  }
  return c;
}

OrbitClass Diverged(const RunOutcome& outcome) {
  OrbitClass c;
  c.kind = OrbitKind::kDiverged;
  c.outcome = outcome;
  return c;
}
}  // namespace

OrbitClass ClassifySeries(std::span<const double> series, const PeriodOptions& options,
                          std::optional<double> lyapunov) {
  if (series.empty()) internal::Fail("classify", "series.size()", "0", ">= 1");
  return FromPeriod(DetectPeriod(series, options), options, lyapunov);
}

OrbitClass ClassifyNetworkOrbit(const NetworkModel& model, const NetworkState& initial,
                                const PeriodOptions& options) {
  options.Validate();
  NetworkState state = initial;
  NetworkWorkspace ws(model);
  const RunOutcome transient = Run(model, state, ws, options.transient);
  if (!transient.ok()) return Diverged(transient);
  const Trajectory window = Simulate(model, state, options.window - 1);
  if (!window.outcome.ok()) return Diverged(window.outcome);
  const int p = DetectPeriod(window.x, options);
  if (p > 0) return FromPeriod(p, options, std::nullopt);
  LyapunovOptions lo;
  lo.transient = 0;
  lo.steps = options.lyapunov_steps;
  const LyapunovResult l = NetworkLyapunov(model, state, lo);
  if (!l.outcome.ok()) return Diverged(l.outcome);
  return FromPeriod(0, options, l.exponent);
}

}  // namespace shoal::osc
