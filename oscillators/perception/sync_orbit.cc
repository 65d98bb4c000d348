#include "oscillators/perception/sync_orbit.h"

#include <fmt/format.h>

#include <cmath>

#include "common/error.h"
#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc::perception {

namespace {
const double kSqrt6 = std::sqrt(6.0);
}  // namespace

std::string_view ToString(SyncCouplingForm form) {
  switch (form) {
    case SyncCouplingForm::kState:
      return "state";
    case SyncCouplingForm::kEmission:
      return "emission";
  }
  return "?";
}

SyncCouplingForm ParseSyncCouplingForm(std::string_view name) {
  static constexpr SyncCouplingForm kAll[] = {SyncCouplingForm::kState,
                                              SyncCouplingForm::kEmission};
  return osc::internal::ParseEnum("coupling_form", name, kAll, &ToString);
}

QuadraticMap SyncMap(SyncCouplingForm form, double alpha, double c) {
  // f(x) = (2 - alpha) x - alpha x^2 (eq:transformedSystem).
  if (form == SyncCouplingForm::kState) return {2.0 - alpha + c, -alpha};
  return {(1.0 + c) * (2.0 - alpha), -(1.0 + c) * alpha};
}

std::optional<PeriodTwoPair> PeriodTwoOrbit(const QuadraticMap& m) {
  // F(F(x)) = x without the fixed points: a^2 x^2 + a (b + 1) x + (b + 1) = 0.
  const double disc = (m.b + 1.0) * (m.b - 3.0);
  if (m.a == 0.0 || !(disc > 0.0)) return std::nullopt;
  const double s = std::sqrt(disc);
  const double r1 = (-(m.b + 1.0) + s) / (2.0 * m.a);
  const double r2 = (-(m.b + 1.0) - s) / (2.0 * m.a);
  return PeriodTwoPair{std::max(r1, r2), std::min(r1, r2)};
}

double PeriodTwoMultiplier(const QuadraticMap& m) {
  // (b + 2ap)(b + 2aq) = b^2 + 2ab(p + q) + 4a^2 pq = b^2 - 2b(b + 1) + 4(b + 1).
  return 4.0 + 2.0 * m.b - m.b * m.b;
}

bool StablePeriodTwo(const QuadraticMap& m) {
  return PeriodTwoOrbit(m).has_value() && std::abs(PeriodTwoMultiplier(m)) < 1.0;
}

double LinearCoefficientFromRatio(double ratio) {
  if (!std::isfinite(ratio) || ratio == 0.0) {
    osc::internal::Fail("sync_orbit", "ratio", fmt::format("{}", ratio), "finite and non-zero");
  }
  // R + 1/R = (p^2 + q^2)/(pq) = (p + q)^2/(pq) - 2 = (b + 1) - 2.
  return ratio + 1.0 / ratio + 1.0;
}

QuadraticMap MapFromOrbit(const PeriodTwoPair& o) {
  if (!(o.high != 0.0 && o.low != 0.0 && o.high != o.low && std::isfinite(o.high) &&
        std::isfinite(o.low))) {
    osc::internal::Fail("sync_orbit", "orbit", fmt::format("{{{}, {}}}", o.high, o.low),
                        "two distinct finite non-zero values");
  }
  // b = (p + q)^2/(pq) - 1 and a = -(p + q)/(pq) from p + q = -(b + 1)/a, pq = (b + 1)/a^2.
  return {o.high / o.low + o.low / o.high + 1.0, -(1.0 / o.high + 1.0 / o.low)};
}

double CouplingFromRatio(SyncCouplingForm form, double alpha, double ratio) {
  const double b = LinearCoefficientFromRatio(ratio);
  if (form == SyncCouplingForm::kState) return b - 2.0 + alpha;
  if (alpha == 2.0) osc::internal::Fail("sync_orbit", "alpha", "2", "!= 2 (emission form)");
  return b / (2.0 - alpha) - 1.0;
}

AlphaAndCoupling AlphaAndCouplingFromOrbit(SyncCouplingForm form, const PeriodTwoPair& orbit) {
  const QuadraticMap m = MapFromOrbit(orbit);
  if (form == SyncCouplingForm::kState) return {-m.a, m.b - 2.0 + (-m.a)};
  // b/a = -(2 - alpha)/alpha  ->  alpha = 2a/(a - b); 1 + c = -a/alpha.
  if (m.a == m.b) osc::internal::Fail("sync_orbit", "orbit", "b == a", "b != a (emission form)");
  const double alpha = 2.0 * m.a / (m.a - m.b);
  return {alpha, -m.a / alpha - 1.0};
}

CouplingInterval StablePeriodTwoCouplings(SyncCouplingForm form, double alpha) {
  osc::internal::CheckFinite("sync_orbit", "alpha", alpha);
  // b in (1 - sqrt 6, -1).
  if (form == SyncCouplingForm::kState) return {alpha - 1.0 - kSqrt6, alpha - 3.0};
  if (!(alpha > 2.0)) {
    osc::internal::Fail("sync_orbit", "alpha", fmt::format("{}", alpha), "> 2 (emission form)");
  }
  // (1 + c)(2 - alpha) in (1 - sqrt 6, -1) with 2 - alpha < 0.
  return {1.0 / (alpha - 2.0) - 1.0, (kSqrt6 - 1.0) / (alpha - 2.0) - 1.0};
}

std::optional<double> RatioSensitivity(SyncCouplingForm form, double alpha, double c) {
  const QuadraticMap m = SyncMap(form, alpha, c);
  const std::optional<PeriodTwoPair> o = PeriodTwoOrbit(m);
  if (!o) return std::nullopt;
  const double r = o->ratio();
  // db/dR = 1 - 1/R^2.
  const double db_dr = 1.0 - 1.0 / (r * r);
  if (db_dr == 0.0) return std::nullopt;
  const double db_dc = form == SyncCouplingForm::kState ? 1.0 : 2.0 - alpha;
  return db_dc / db_dr;
}

}  // namespace shoal::osc::perception
