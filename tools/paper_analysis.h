#pragma once
/// Analyses behind `shoal paper` that the oscillators/ library does not provide as such:
/// locating bifurcation points by bisection on a spectral radius, and the period-2 orbit of
/// the delayed-feedback system (eq:delayed3eqs family) with its Floquet multipliers.

#include <complex>
#include <functional>
#include <string_view>

#include "oscillators/delayed.h"
#include "oscillators/second_iterate.h"

namespace shoal::tools {

/// How a stable state loses stability at a bifurcation point.
enum class BifurcationType {
  kPeriodDoubling,  ///< a real multiplier leaves the unit circle through -1
  kNeimarkSacker,   ///< a complex-conjugate pair leaves it (|lambda| = 1, Im != 0)
  kFold,            ///< a real multiplier leaves it through +1 (fold / pitchfork)
};
/// "period-doubling" / "Neimark-Sacker" / "fold".
std::string_view ToString(BifurcationType type);

/// A located bifurcation point.
struct BifurcationPoint {
  double parameter = 0.0;           ///< where the spectral radius crosses 1
  std::complex<double> multiplier;  ///< the critical multiplier just on the stable side
  BifurcationType type = BifurcationType::kFold;
};

/// Bisection for the parameter p in [stable, unstable] (either order) at which
/// `radius(p)` crosses 1, to |dp| <= tolerance. `radius` returns the spectral radius and
/// writes the critical multiplier. Throws shoal::NumericalError when radius(stable) >= 1 or
/// radius(unstable) < 1 (no crossing bracketed).
BifurcationPoint BisectBifurcation(
    const std::function<double(double, std::complex<double>*)>& radius,
    double stable,
    double unstable,
    double tolerance);

/// Smallest spectral radius over the real period-2 states (F(x) != x) of the m = 2 coupled
/// pair's second iterate (oscillators/second_iterate.h) at (alpha, k2): < 1 iff some
/// period-2 motion is linearly stable. Writes the multiplier of largest modulus of that
/// state to *critical (may be null). Returns +inf when there is no real period-2 state.
double CoupledPairMinRadius(double alpha,
                            double k2,
                            const osc::SecondIterateOptions& options,
                            std::complex<double>* critical);

/// Period-2 orbit (p, q) of the delayed system x' = f(x) + k3 x_{n-1} + k4 x_{n-2} of `form`:
/// p = f(q) + k3 p + k4 q, q = f(p) + k3 q + k4 p, with its Floquet matrix
/// M = J(q) J(p) (J = eq:delyedJacobian) and spectral radius.
struct DelayedPeriodTwo {
  double p = 0.0;
  double q = 0.0;
  double radius = 0.0;            ///< max |eig M|
  std::complex<double> critical;  ///< eigenvalue of largest modulus
};

/// Newton from (p0, q0) for the period-2 orbit. Throws shoal::NumericalError when Newton does
/// not converge to a genuine 2-cycle (|p - q| > 1e-8) within 100 iterations.
DelayedPeriodTwo SolveDelayedPeriodTwo(
    osc::DelayedForm form, double alpha, double k3, double k4, double p0, double q0);

/// First period doubling of the delayed system: the alpha in [lo, hi] at which the stationary
/// state x = 0 loses stability (bisection on osc::DelayedStationaryStates' spectral radius;
/// x = 0 must be stable at lo and unstable at hi).
BifurcationPoint DelayedFirstBifurcation(
    osc::DelayedForm form, double k3, double k4, double lo, double hi);

/// Second period doubling: the alpha in (start, hi] at which the period-2 orbit loses
/// stability. `start` must lie where a stable period-2 orbit attracts x0 = 0.05 (it is found
/// by iteration there and continued in alpha with Newton).
BifurcationPoint DelayedSecondBifurcation(
    osc::DelayedForm form, double k3, double k4, double start, double hi);

}  // namespace shoal::tools
