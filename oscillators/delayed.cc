#include "oscillators/delayed.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/quadratic.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

std::string_view ToString(DelayedForm form) {
  switch (form) {
    case DelayedForm::kDelayed3Eqs:
      return "delayed3eqs";
    case DelayedForm::kStrayAlpha:
      return "stray-alpha";
    case DelayedForm::kLogisticForm:
      return "logistic";
  }
  return "?";
}

DelayedForm ParseDelayedForm(std::string_view name) {
  static constexpr DelayedForm kAll[] = {DelayedForm::kDelayed3Eqs, DelayedForm::kStrayAlpha,
                                         DelayedForm::kLogisticForm};
  return internal::ParseEnum("delayed_form", name, kAll, &ToString);
}

MapKind MapOf(DelayedForm form) {
  switch (form) {
    case DelayedForm::kDelayed3Eqs:
      return MapKind::kTransformed;
    case DelayedForm::kStrayAlpha:
      return MapKind::kStrayAlpha;
    case DelayedForm::kLogisticForm:
      return MapKind::kLogistic;
  }
  return MapKind::kTransformed;
}

Eigen::Matrix3d DelayedJacobian(DelayedForm form, double alpha, double k3, double k4, double x) {
  // eq:delyedJacobian with the variant's f'(x) in the top-left entry.
  Eigen::Matrix3d j;
  j << MapDerivative(MapOf(form), alpha, x), k3, k4, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  return j;
}

std::array<std::complex<double>, 3> Eigenvalues3(const Eigen::Matrix3d& jacobian) {
  Eigen::EigenSolver<Eigen::Matrix3d> solver(jacobian, /*computeEigenvectors=*/false);
  std::array<std::complex<double>, 3> ev;
  for (int i = 0; i < 3; ++i) ev[static_cast<size_t>(i)] = solver.eigenvalues()[i];
  std::sort(ev.begin(), ev.end(), [](const std::complex<double>& a, const std::complex<double>& b) {
    const double ma = std::abs(a), mb = std::abs(b);
    if (ma != mb) return ma > mb;
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  return ev;
}

std::vector<DelayedStationaryState> DelayedStationaryStates(DelayedForm form, double alpha,
                                                           double k3, double k4) {
  internal::CheckFinite("delayed", "alpha", alpha);
  if (alpha == 0.0) internal::Fail("delayed", "alpha", "0", "non-zero");
  internal::CheckFinite("delayed", "k3", k3);
  internal::CheckFinite("delayed", "k4", k4);
  // x = A x^2 + B x + (k3 + k4) x  ->  x = 0 or x = (1 - B - k3 - k4) / A.
  const internal::Quadratic q = internal::QuadraticOf(MapOf(form), alpha);
  std::vector<double> xs{0.0};
  const double x2 = (1.0 - q.b - k3 - k4) / q.a;
  if (x2 != 0.0) xs.push_back(x2);
  std::vector<DelayedStationaryState> out;
  for (double x : xs) {
    DelayedStationaryState s;
    s.x = x;
    s.eigenvalues = Eigenvalues3(DelayedJacobian(form, alpha, k3, k4, x));
    s.spectral_radius = std::abs(s.eigenvalues[0]);
    s.stable = s.spectral_radius < 1.0;
    out.push_back(s);
  }
  return out;
}

}  // namespace shoal::osc
