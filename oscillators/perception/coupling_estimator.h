#pragma once
/// Online estimate of the total coupling a device receives, G_i = sum_{j != i} g_ij, from its
/// own emitted and received samples (the `coupling_sum` quantity).
///
/// Model (docs/perception.md, "Coupling-sum estimator"): with the group moving in phase with
/// equal amplitudes (any period: period two, but also synchronised chaos) every partner's
/// emission equals the own one, so the receiver's input is (g_ii + G_i) times the own
/// emission and the sample at the ADC instant is
///   xi^w_n = T u_n + b + eps_n,   u_n = gamma(sign(s h_n)) h_n,   T = g_ii + kappa G_i,
/// with h_n the replica's high-passed own emission (receiver_replica.h), s = sign(g_ii),
/// b the offset and eps the noise (Gaussian in the chain model, plus ADC rounding). T and b
/// are fitted by exponentially weighted least squares with memory `horizon` ticks, and
///   G_i = (T - g_ii) / kappa,
/// with g_ii from the self-calibration (self_path.h) and kappa the partners' lag factor:
/// 1 when their clocks tick together with the own (kAligned), the mean over a uniform lag
/// (kUniform: unknown clock phases), or PartnerLagFactor(lag) (kGivenLag).
///
/// The least-squares fit of T is unbiased and efficient under the model: its variance equals
/// the Cramer-Rao bound sigma^2 / sum w (u - u_bar)^2 (weighted); with the calibration's
/// uncertainty of g_ii (48 samples against the fit's ~2 horizon) it is reported as std_error.
/// Departures from the model (partners in anti-phase, unequal amplitudes, other lags) bias G;
/// docs/perception.md measures them.
///
/// Cost per tick: the replica (<= 3 exp) + ~25 flops; Read: ~30 flops, 1 sqrt, 2 divisions.
/// State: replica (32 B) + 7 sums, 2 counters, the last regressor (120 B in double).

#include <cstdint>
#include <string_view>

#include "oscillators/perception/device_tick.h"
#include "oscillators/perception/receiver_replica.h"

namespace shoal::osc::perception {

/// How the partners' ticks sit relative to the own read instant.
enum class PartnerTiming { kAligned, kUniform, kGivenLag };
std::string_view ToString(PartnerTiming timing);          ///< "aligned" / "uniform" / "lag"
PartnerTiming ParsePartnerTiming(std::string_view name);  ///< throws shoal::InputError

/// Settings. Plain fields for sweeps.
struct CouplingEstimatorSpec {
  ReceiverReplicaSpec receiver;
  /// g_ii [map units per map unit], from SelfPathFromSignK1 / SelfPathFromSingleK1; finite.
  double self_gain = 0.0;
  /// se(g_ii) from the calibration (SelfPath::self_gain_std_error), >= 0: it enters
  /// std_error, since G = (T - g_ii)/kappa inherits it.
  double self_gain_std_error = 0.0;
  PartnerTiming partner_timing = PartnerTiming::kAligned;
  double partner_lag = 0.0;  ///< kGivenLag: time from a partner's tick to the own read [s]
  double horizon = 256.0;    ///< memory of the fit [ticks], >= 4
  int warmup = 16;           ///< first ticks not fitted (high-pass and partners settling), >= 0
  int min_samples = 32;      ///< fitted ticks before an estimate is valid, >= 3
  /// Smallest weighted standard deviation of u [map units] for a valid fit: 1e-3 is 1% of
  /// the period-two amplitude; below it the device is near its fixed point and T is
  /// unidentifiable.
  double min_excitation = 1e-3;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "coupling_estimator") const;
};

/// Validated estimator with derived constants.
class CouplingEstimatorModel {
 public:
  explicit CouplingEstimatorModel(const CouplingEstimatorSpec& spec);
  const CouplingEstimatorSpec& spec() const { return spec_; }
  const ReceiverReplicaModel& receiver() const { return receiver_; }
  double forgetting() const { return lambda_; }     ///< lambda = 1 - 1/horizon
  double partner_factor() const { return kappa_; }  ///< kappa
  /// u_n for a replica output h (the regressor of the fit).
  double Regressor(double h) const {
    return receiver_.GainFactor((h >= 0.0) == path_positive_) * h;
  }

 private:
  CouplingEstimatorSpec spec_;
  ReceiverReplicaModel receiver_;
  double lambda_ = 0.0;
  double kappa_ = 1.0;
  bool path_positive_ = true;
};

/// What changes every tick.
struct CouplingEstimatorState {
  ReceiverReplicaState replica;
  int64_t ticks = 0;                                                   ///< ticks seen
  int64_t fitted = 0;                                                  ///< ticks in the fit
  double s1 = 0, s1sq = 0, su = 0, suu = 0, sw = 0, suw = 0, sww = 0;  ///< weighted sums
  double last_u = 0.0;     ///< regressor of the last tick
  bool last_used = false;  ///< the last tick entered the fit (not warm-up, not saturated)
};

/// The estimate now.
struct CouplingEstimate {
  bool valid = false;
  double total_gain = 0.0;    ///< T [map units per map unit]
  double offset = 0.0;        ///< b [map units]
  double coupling_sum = 0.0;  ///< G_i
  /// of G_i: sqrt(fit^2 + calibration^2) / kappa, the fit's from the residual scatter
  /// (Cramer-Rao under the model), the calibration's from self_gain_std_error.
  double std_error = 0.0;
  double fit_std_error = 0.0;  ///< the fit's part alone [of G_i]
  double residual_rms = 0.0;   ///< sigma of eps [map units]
  double excitation = 0.0;     ///< weighted standard deviation of u [map units]
};

/// Feeds one tick.
void StepCouplingEstimator(const CouplingEstimatorModel& model,
                           CouplingEstimatorState& state,
                           const DeviceTick& tick);
/// The fit now.
CouplingEstimate ReadCouplingEstimator(const CouplingEstimatorModel& model,
                                       const CouplingEstimatorState& state);

}  // namespace shoal::osc::perception
