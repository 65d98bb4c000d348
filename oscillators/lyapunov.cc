#include "oscillators/lyapunov.h"

#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"

namespace shoal::osc {

namespace {
constexpr double kTiny = 1e-300;  // floor of |f'| and of the separation (ln 0 = -inf)
}  // namespace

void LyapunovOptions::Validate(std::string_view where) const {
  internal::CheckIntRange(where, "transient", transient, 0, INT64_MAX);
  internal::CheckIntRange(where, "steps", steps, 1, INT64_MAX);
  internal::CheckPositive(where, "perturbation", perturbation);
}

LyapunovResult MapLyapunov(MapKind kind, double alpha, double x0, const LyapunovOptions& options) {
  options.Validate();
  internal::CheckFinite("lyapunov", "alpha", alpha);
  internal::CheckFinite("lyapunov", "x0", x0);
  LyapunovResult r;
  double x = x0;
  for (int64_t n = 0; n < options.transient + options.steps; ++n) {
    if (n >= options.transient) {
      r.exponent += std::log(std::max(std::fabs(MapDerivative(kind, alpha, x)), kTiny));
    }
    x = EvalMap(kind, alpha, x);
    if (!(std::fabs(x) <= kDefaultDivergenceThreshold)) {
      r.exponent = 0.0;
      r.outcome = {RunStatus::kDiverged, n + 1};
      return r;
    }
  }
  r.exponent /= static_cast<double>(options.steps);
  return r;
}

namespace {
// Squared distance between two network states over everything that carries memory.
double Distance2(const NetworkState& a, const NetworkState& b) {
  double d = (a.x - b.x).squaredNorm() + (a.x_prev1 - b.x_prev1).squaredNorm() +
             (a.x_prev2 - b.x_prev2).squaredNorm();
  for (size_t k = 0; k < a.mirror_history.size(); ++k) {
    const double e = a.mirror_history[k] - b.mirror_history[k];
    d += e * e;
  }
  return d;
}

// b = a + (b - a) * s.
void Rescale(const NetworkState& a, NetworkState& b, double s) {
  b.x = a.x + (b.x - a.x) * s;
  b.x_prev1 = a.x_prev1 + (b.x_prev1 - a.x_prev1) * s;
  b.x_prev2 = a.x_prev2 + (b.x_prev2 - a.x_prev2) * s;
  for (size_t k = 0; k < a.mirror_history.size(); ++k) {
    b.mirror_history[k] = a.mirror_history[k] + (b.mirror_history[k] - a.mirror_history[k]) * s;
  }
}

// Fixed pseudo-random unit direction in x (deterministic, not aligned with the synchronous
// manifold) scaled to `size`.
void Perturb(const NetworkState& a, NetworkState& b, double size) {
  Rng rng(0x5eedull);
  Eigen::VectorXd dir(a.x.size());
  for (Eigen::Index i = 0; i < dir.size(); ++i) dir[i] = rng.Uniform(-1.0, 1.0);
  if (dir.norm() == 0.0) dir.setOnes();
  b = a;
  b.x += dir.normalized() * size;
}
}  // namespace

LyapunovResult NetworkLyapunov(const NetworkModel& model, const NetworkState& initial,
                               const LyapunovOptions& options) {
  options.Validate();
  LyapunovResult r;
  NetworkState a = initial;
  NetworkWorkspace ws(model);
  r.outcome = Run(model, a, ws, options.transient);
  if (!r.outcome.ok()) return r;
  NetworkState b;
  Perturb(a, b, options.perturbation);
  const double d0 = options.perturbation;
  double sum = 0.0;
  for (int64_t n = 0; n < options.steps; ++n) {
    // Same update order for both: b is a copy of a, including the order stream.
    b.order_rng = a.order_rng;
    if (!Step(model, a, ws)) {
      r.outcome = a.outcome;
      return r;
    }
    if (!Step(model, b, ws)) {  // the perturbed copy left the bound: restart it from a
      Perturb(a, b, d0);
      sum += std::log(kDefaultDivergenceThreshold / d0);
      continue;
    }
    const double d = std::sqrt(Distance2(a, b));
    sum += std::log(std::max(d, kTiny) / d0);
    if (d > 0.0) {
      Rescale(a, b, d0 / d);
    } else {
      Perturb(a, b, d0);
    }
  }
  r.exponent = sum / static_cast<double>(options.steps);
  return r;
}

}  // namespace shoal::osc
