#pragma once
/// The delayed-feedback family of Sec. II-C and its linear stability.
///
/// The paper prints this family in three mutually inconsistent forms; each is a named variant:
///
/// - kDelayed3Eqs: x' = x(2 - a x - a) + k3 y + k4 z, y' = x, z' = y        (eq:delayed3eqs)
///   Its Jacobian is exactly eq:delyedJacobian (top-left entry 2 - 2 x a - a), but its
///   non-zero stationary state is x = (1 - a + k3 + k4)/a, NOT the printed one.
/// - kStrayAlpha: x' = a x(2 - a x - a) + k3 y + k4 z                       (eq:coupledSystemDF
///   as printed). Non-zero stationary state (2a - a^2 - 1 + k3 + k4)/a^2; matches neither
///   the printed stationary state nor the printed Jacobian.
/// - kLogisticForm: x' = a x(1 - x) + k3 y + k4 z. The only reading whose non-zero
///   stationary state is the printed {0, (a - 1 + k3 + k4)/a} (solve x = a x(1-x) + (k3+k4) x).
///   Its Jacobian's top-left entry is a - 2 a x.
///
/// As a network (network.h), each variant is m = 1 with MapKind kTransformed, kStrayAlpha or
/// kLogistic respectively and NetworkSpec::k3, k4 (history x_{-1} = x_{-2} = x_0).
///
/// Which paper claims each reproduces (tests/oscillators/delayed_test.cc, ClassifyNetworkOrbit
/// with 5000 transient steps):
/// - kDelayed3Eqs: eq:delyedJacobian exactly; fig:BFDelay1 (0.45 x_{n-1} moves the first period
///   doubling back from alpha = 3 to 3 - k3 = 2.55); fig:BFDelay2's backward shift of the second
///   doubling (-0.45 x_{n-1} - 0.45 x_{n-2}: period 4 from alpha ~ 3.105 instead of 1 + sqrt 6).
///   Not the printed stationary state. Its k3 sweep at alpha = 3.1 (fig:BFDelayK21) is
///   quasi-periodic near k3 = -0.1 but a fixed point for k3 in [-0.8, -0.2].
/// - kStrayAlpha: at alpha = 3.1 every orbit diverges (alpha (2 - alpha) < -3), so it cannot be
///   the model behind any alpha = 3.1 figure; kept because it is what eq:coupledSystemDF prints.
/// - kLogisticForm: the printed stationary state {0, (a-1+k3+k4)/a}; at alpha = 3.1 its k3 sweep
///   turns non-periodic at k3 ~ -0.0333 (the end of fig:BFDelayK21's printed range) but is a
///   fixed point for k3 in [-0.5, -0.05].

#include <array>
#include <complex>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "oscillators/map.h"

namespace shoal::osc {

/// Reading of the delayed-feedback equations (see file comment).
enum class DelayedForm { kDelayed3Eqs, kStrayAlpha, kLogisticForm };

/// "delayed3eqs" / "stray-alpha" / "logistic".
std::string_view ToString(DelayedForm form);
/// Inverse of ToString; throws shoal::InputError.
DelayedForm ParseDelayedForm(std::string_view name);
/// Local map of the variant: kTransformed / kStrayAlpha / kLogistic.
MapKind MapOf(DelayedForm form);

/// A stationary state x = y = z of the 3-dimensional delayed system with its linear stability.
struct DelayedStationaryState {
  double x = 0.0;
  std::array<std::complex<double>, 3> eigenvalues;  ///< of the Jacobian at x
  double spectral_radius = 0.0;                     ///< max |lambda|
  bool stable = false;                              ///< spectral_radius < 1
};

/// The non-periodic stationary states of the variant (x = 0 first, then the non-zero one when
/// it exists and differs). Throws shoal::InputError when alpha = 0 or a value is not finite.
std::vector<DelayedStationaryState> DelayedStationaryStates(DelayedForm form, double alpha,
                                                           double k3, double k4);

/// The 3x3 Jacobian [[f'(x), k3, k4], [1, 0, 0], [0, 1, 0]] (eq:delyedJacobian for
/// kDelayed3Eqs) at the state x = y = z.
Eigen::Matrix3d DelayedJacobian(DelayedForm form, double alpha, double k3, double k4, double x);

/// Eigenvalues of a real 3x3 matrix (Eigen's real Schur), sorted by decreasing modulus.
std::array<std::complex<double>, 3> Eigenvalues3(const Eigen::Matrix3d& jacobian);

}  // namespace shoal::osc
