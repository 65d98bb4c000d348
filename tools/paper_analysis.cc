#include "tools/paper_analysis.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "common/error.h"
#include "oscillators/map.h"

namespace shoal::tools {
namespace {

// A multiplier counts as real when its imaginary part is below this: the eigen solvers return
// conjugate pairs with |Im| ~ 1e-16 for real eigenvalues; a genuine Neimark-Sacker pair near
// the crossing has |Im| = O(0.1..1).
constexpr double kRealMultiplierTol = 1e-6;

BifurcationType Classify(std::complex<double> lambda) {
  if (std::abs(lambda.imag()) > kRealMultiplierTol) return BifurcationType::kNeimarkSacker;
  return lambda.real() < 0.0 ? BifurcationType::kPeriodDoubling : BifurcationType::kFold;
}

double SpectralRadius(const Eigen::Matrix3d& m, std::complex<double>* critical) {
  const auto ev = osc::Eigenvalues3(m);  // sorted by decreasing modulus
  if (critical != nullptr) *critical = ev[0];
  return std::abs(ev[0]);
}

Eigen::Matrix3d DelayedJ(osc::DelayedForm form, double alpha, double k3, double k4, double x) {
  return osc::DelayedJacobian(form, alpha, k3, k4, x);
}

}  // namespace

std::string_view ToString(BifurcationType type) {
  switch (type) {
    case BifurcationType::kPeriodDoubling:
      return "period-doubling";
    case BifurcationType::kNeimarkSacker:
      return "Neimark-Sacker";
    case BifurcationType::kFold:
      return "fold";
  }
  return "?";
}

BifurcationPoint BisectBifurcation(
    const std::function<double(double, std::complex<double>*)>& radius,
    double stable,
    double unstable,
    double tolerance) {
  std::complex<double> lambda;
  const double r_stable = radius(stable, &lambda);
  std::complex<double> dummy;
  const double r_unstable = radius(unstable, &dummy);
  if (!(r_stable < 1.0) || !(r_unstable >= 1.0)) {
    std::ostringstream msg;
    msg << "bifurcation not bracketed: spectral radius " << r_stable << " at " << stable
        << " (must be < 1) and " << r_unstable << " at " << unstable
        << " (must be >= 1); widen or move the bracket";
    throw NumericalError(msg.str());
  }
  // Invariant: radius(stable) < 1 <= radius(unstable).
  while (std::abs(unstable - stable) > tolerance) {
    const double mid = 0.5 * (stable + unstable);
    std::complex<double> l;
    if (radius(mid, &l) < 1.0) {
      stable = mid;
      lambda = l;
    } else {
      unstable = mid;
    }
  }
  BifurcationPoint point;
  point.parameter = 0.5 * (stable + unstable);
  point.multiplier = lambda;
  point.type = Classify(lambda);
  return point;
}

double CoupledPairMinRadius(double alpha,
                            double k2,
                            const osc::SecondIterateOptions& options,
                            std::complex<double>* critical) {
  const auto states = osc::CoupledPairStationaryStates(alpha, k2, options);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : states) {
    if (!s.real || s.fixed_point_of_f) continue;
    const auto& ev = s.eigenvalues;
    const int top = std::abs(ev[0]) >= std::abs(ev[1]) ? 0 : 1;
    const double r = std::abs(ev[top]);
    if (r < best) {
      best = r;
      if (critical != nullptr) *critical = ev[top];
    }
  }
  return best;
}

DelayedPeriodTwo SolveDelayedPeriodTwo(
    osc::DelayedForm form, double alpha, double k3, double k4, double p0, double q0) {
  const osc::MapKind kind = osc::MapOf(form);
  // Residual of the 2-cycle (x_{n+1} = p when x_n = q, x_{n-1} = p, x_{n-2} = q):
  //   r1 = f(q) + k3 p + k4 q - p,  r2 = f(p) + k3 q + k4 p - q.
  Eigen::Vector2d v(p0, q0);
  bool converged = false;
  for (int it = 0; it < 100 && !converged; ++it) {
    const double p = v[0], q = v[1];
    const Eigen::Vector2d r(osc::EvalMap(kind, alpha, q) + k3 * p + k4 * q - p,
                            osc::EvalMap(kind, alpha, p) + k3 * q + k4 * p - q);
    Eigen::Matrix2d jac;
    jac << k3 - 1.0, osc::MapDerivative(kind, alpha, q) + k4,
        osc::MapDerivative(kind, alpha, p) + k4, k3 - 1.0;
    const Eigen::Vector2d dv = jac.fullPivLu().solve(-r);
    if (!dv.allFinite()) break;
    v += dv;
    converged = dv.norm() < 1e-14 * (1.0 + v.norm()) || r.norm() < 1e-15;
  }
  const double p = v[0], q = v[1];
  const double res = std::abs(osc::EvalMap(kind, alpha, q) + k3 * p + k4 * q - p) +
                     std::abs(osc::EvalMap(kind, alpha, p) + k3 * q + k4 * p - q);
  if (!v.allFinite() || res > 1e-12 || std::abs(p - q) <= 1e-8) {
    std::ostringstream msg;
    msg << "delayed period-2 orbit not found at alpha = " << alpha << ", k3 = " << k3
        << ", k4 = " << k4 << " (residual " << res << ", |p - q| = " << std::abs(p - q)
        << "); start closer to the orbit";
    throw NumericalError(msg.str());
  }
  DelayedPeriodTwo out;
  out.p = p;
  out.q = q;
  const Eigen::Matrix3d m = DelayedJ(form, alpha, k3, k4, q) * DelayedJ(form, alpha, k3, k4, p);
  out.radius = SpectralRadius(m, &out.critical);
  return out;
}

BifurcationPoint DelayedFirstBifurcation(
    osc::DelayedForm form, double k3, double k4, double lo, double hi) {
  auto radius = [&](double alpha, std::complex<double>* critical) {
    const auto states = osc::DelayedStationaryStates(form, alpha, k3, k4);
    SHOAL_CHECK(!states.empty() && states[0].x == 0.0) << "x = 0 must be listed first";
    if (critical != nullptr) *critical = states[0].eigenvalues[0];
    return states[0].spectral_radius;
  };
  // 1e-12 in alpha: far below every quoted digit, above the eigen solver's rounding.
  return BisectBifurcation(radius, lo, hi, 1e-12);
}

BifurcationPoint DelayedSecondBifurcation(
    osc::DelayedForm form, double k3, double k4, double start, double hi) {
  const osc::MapKind kind = osc::MapOf(form);
  // Find the attracting 2-cycle at `start` by iteration (x_{-1} = x_{-2} = x_0 = 0.05).
  double x = 0.05, y = 0.05, z = 0.05;
  for (int n = 0; n < 20000; ++n) {
    const double next = osc::EvalMap(kind, start, x) + k3 * y + k4 * z;
    z = y;
    y = x;
    x = next;
    if (!std::isfinite(x) || std::abs(x) > 1e3) {
      throw NumericalError("delayed system diverged at the start of the continuation (alpha = " +
                           std::to_string(start) + "); choose a start inside the period-2 range");
    }
  }
  DelayedPeriodTwo orbit = SolveDelayedPeriodTwo(form, start, k3, k4, y, x);
  if (!(orbit.radius < 1.0)) {
    throw NumericalError("period-2 orbit at the continuation start alpha = " +
                         std::to_string(start) + " is not stable; start below the bifurcation");
  }
  // Continue in alpha (step 1e-3) until the orbit becomes unstable, then bisect with Newton
  // started from the last stable orbit (each evaluation continues from the nearest bracket end).
  constexpr double kStep = 1e-3;
  double a_stable = start;
  DelayedPeriodTwo at_stable = orbit;
  double a = start;
  for (;;) {
    a = std::min(a + kStep, hi);
    const DelayedPeriodTwo next = SolveDelayedPeriodTwo(form, a, k3, k4, at_stable.p, at_stable.q);
    if (next.radius >= 1.0) break;
    a_stable = a;
    at_stable = next;
    if (a >= hi) {
      throw NumericalError("period-2 orbit of the delayed system still stable at alpha = " +
                           std::to_string(hi) + "; raise the upper end");
    }
  }
  auto radius = [&](double alpha, std::complex<double>* critical) {
    const DelayedPeriodTwo o = SolveDelayedPeriodTwo(form, alpha, k3, k4, at_stable.p, at_stable.q);
    if (critical != nullptr) *critical = o.critical;
    return o.radius;
  };
  return BisectBifurcation(radius, a_stable, a, 1e-12);
}

}  // namespace shoal::tools
