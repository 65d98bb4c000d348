#include "oscillators/perception/coupling_estimator.h"

#include <algorithm>
#include <cmath>

#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc::perception {

std::string_view ToString(PartnerTiming timing) {
  switch (timing) {
    case PartnerTiming::kAligned:
      return "aligned";
    case PartnerTiming::kUniform:
      return "uniform";
    case PartnerTiming::kGivenLag:
      return "lag";
  }
  return "?";
}

PartnerTiming ParsePartnerTiming(std::string_view name) {
  static constexpr PartnerTiming kAll[] = {PartnerTiming::kAligned, PartnerTiming::kUniform,
                                           PartnerTiming::kGivenLag};
  return osc::internal::ParseEnum("partner_timing", name, kAll, &ToString);
}

void CouplingEstimatorSpec::Validate(std::string_view where) const {
  receiver.Validate(std::string(where) + ".receiver");
  osc::internal::CheckFinite(where, "self_gain", self_gain);
  osc::internal::CheckNonNegative(where, "self_gain_std_error", self_gain_std_error);
  if (partner_timing == PartnerTiming::kGivenLag &&
      !(partner_lag >= 0.0 && partner_lag < receiver.period)) {
    osc::internal::Fail(where, "partner_lag", std::to_string(partner_lag),
                        "in [0, receiver.period)");
  }
  osc::internal::CheckRange(where, "horizon", horizon, 4.0, 1e12);
  osc::internal::CheckIntRange(where, "warmup", warmup, 0, 1000000000);
  osc::internal::CheckIntRange(where, "min_samples", min_samples, 3, 1000000000);
  osc::internal::CheckNonNegative(where, "min_excitation", min_excitation);
}

CouplingEstimatorModel::CouplingEstimatorModel(const CouplingEstimatorSpec& spec)
    : spec_(spec), receiver_((spec.Validate(), spec.receiver)) {
  lambda_ = 1.0 - 1.0 / spec_.horizon;
  path_positive_ = spec_.self_gain >= 0.0;
  switch (spec_.partner_timing) {
    case PartnerTiming::kAligned:
      kappa_ = 1.0;
      break;
    case PartnerTiming::kUniform:
      kappa_ = UniformLagFactor(receiver_);
      break;
    case PartnerTiming::kGivenLag:
      kappa_ = PartnerLagFactor(receiver_, spec_.partner_lag);
      break;
  }
}

void StepCouplingEstimator(const CouplingEstimatorModel& model,
                           CouplingEstimatorState& s,
                           const DeviceTick& tick) {
  const double h = StepReceiverReplica(model.receiver(), s.replica, tick.time, tick.emitted);
  const double u = model.Regressor(h);
  const double w = tick.received;
  ++s.ticks;
  s.last_u = u;
  s.last_used = s.ticks > model.spec().warmup && std::isfinite(w) && !model.receiver().Saturated(w);
  if (!s.last_used) return;
  // Exponentially weighted sums: every older sample loses a factor lambda per tick.
  const double l = model.forgetting();
  s.s1 = l * s.s1 + 1.0;
  s.s1sq = l * l * s.s1sq + 1.0;
  s.su = l * s.su + u;
  s.suu = l * s.suu + u * u;
  s.sw = l * s.sw + w;
  s.suw = l * s.suw + u * w;
  s.sww = l * s.sww + w * w;
  ++s.fitted;
}

CouplingEstimate ReadCouplingEstimator(const CouplingEstimatorModel& model,
                                       const CouplingEstimatorState& s) {
  CouplingEstimate e;
  if (s.fitted < model.spec().min_samples || !(s.s1 > 0)) return e;
  // Weighted least squares of w = T u + b: centred sums.
  const double u_bar = s.su / s.s1;
  const double w_bar = s.sw / s.s1;
  const double cuu = std::max(0.0, s.suu - s.su * u_bar);  // sum w (u - u_bar)^2
  const double cuw = s.suw - s.su * w_bar;
  const double cww = std::max(0.0, s.sww - s.sw * w_bar);
  e.excitation = std::sqrt(cuu / s.s1);
  if (!(cuu > 0) || e.excitation < model.spec().min_excitation) return e;
  e.total_gain = cuw / cuu;
  e.offset = w_bar - e.total_gain * u_bar;
  // Residual sum of squares, cww - T cuw (the centred normal equations).
  const double rss = std::max(0.0, cww - e.total_gain * cuw);
  // Effective degrees of freedom of the weighted fit: (sum w)^2 / sum w^2 samples, minus 2.
  const double n_eff = s.s1 * s.s1 / s.s1sq;
  const double sigma2 = n_eff > 2.0 ? rss / s.s1 * n_eff / (n_eff - 2.0) : rss / s.s1;
  e.residual_rms = std::sqrt(sigma2);
  const double kappa = model.partner_factor();
  e.coupling_sum = (e.total_gain - model.spec().self_gain) / kappa;
  // Var(T) = sigma^2 sum w^2 (u - u_bar)^2 / (sum w (u - u_bar)^2)^2, with (u - u_bar)^2
  // ~ constant (period two): sigma^2 (s1sq / s1) / cuu.
  const double fit = std::sqrt(sigma2 * (s.s1sq / s.s1) / cuu);
  const double cal = model.spec().self_gain_std_error;
  e.fit_std_error = fit / std::abs(kappa);
  e.std_error = std::sqrt(fit * fit + cal * cal) / std::abs(kappa);
  e.valid = std::isfinite(e.coupling_sum) && std::isfinite(e.std_error);
  return e;
}

}  // namespace shoal::osc::perception
