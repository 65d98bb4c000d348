#include "oscillators/perception/self_path.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc::perception {

void SelfCalibrationReplay::Validate(std::string_view where) const {
  osc::internal::CheckFinite(where, "alpha", alpha);
  osc::internal::CheckFinite(where, "x0", x0);
  osc::internal::CheckIntRange(where, "steps", steps, 2, 100000000);
  osc::internal::CheckIntRange(where, "discard", discard, 0, steps - 1);
  osc::internal::CheckNonNegative(where, "k_dac", k_dac);
  osc::internal::CheckIntRange(where, "dac_bits", dac_bits, 2, 24);
  receiver.Validate(std::string(where) + ".receiver");
}

namespace {

// Per-sign sums of the replayed calibration: sum e u, sum e, sum e^2.
struct SignSums {
  double eu = 0, e = 0, ee = 0;
  int count = 0;
};
struct ReplaySums {
  SignSums pos, neg, all;
};

// `positive_path`: the sign of g_ii, which sets the amplifier's input sign, sign(g_ii h).
ReplaySums Replay(const SelfCalibrationReplay& r, bool positive_path) {
  r.Validate();
  const ReceiverReplicaModel model(r.receiver);
  ReceiverReplicaState state;
  // Signed DAC codes in [-2^(bits-1), 2^(bits-1) - 1] (engine/hardware_chain.h, DacCode).
  const double half = std::ldexp(1.0, r.dac_bits - 1);
  auto quantise = [&](double v) {
    return r.k_dac > 0 ? std::clamp(std::round(r.k_dac * v), -half, half - 1) / r.k_dac : v;
  };
  ReplaySums s;
  double x = r.x0;
  for (int k = 0; k < r.steps; ++k) {
    const double exact = EvalMap(r.map, r.alpha, x);
    const double e = quantise(exact);
    const double h = StepReceiverReplica(model, state, k * r.receiver.period, e);
    if (k >= r.discard && e != 0.0) {
      const double u = model.GainFactor((h >= 0.0) == positive_path) * h;
      SignSums& side = e > 0 ? s.pos : s.neg;
      for (SignSums* t : {&side, &s.all}) {
        t->eu += e * u;
        t->e += e;
        t->ee += e * e;
        ++t->count;
      }
    }
    x = exact;  // k2 = 0 during calibration
    if (!std::isfinite(x) || std::abs(x) > 1e3) {
      throw InputError("self_calibration_replay: the calibration orbit from x0 = " +
                       std::to_string(r.x0) + " diverges at alpha = " + std::to_string(r.alpha));
    }
  }
  return s;
}

SelfPath SolveSign(const ReplaySums& s, double k1_positive, double k1_negative, double sigma) {
  if (s.pos.count == 0 || s.neg.count == 0) {
    throw InputError("self_path: the replayed calibration orbit has " +
                     std::to_string(s.pos.count) + " positive and " + std::to_string(s.neg.count) +
                     " negative emissions; a sign-dependent k1 needs both");
  }
  // k1_+- = g A_+- + b B_+-.
  const double ap = s.pos.eu / s.pos.ee, bp = s.pos.e / s.pos.ee;
  const double an = s.neg.eu / s.neg.ee, bn = s.neg.e / s.neg.ee;
  const double det = ap * bn - an * bp;
  if (!(std::abs(det) > 1e-12 * (std::abs(ap * bn) + std::abs(an * bp)))) {
    throw NumericalError("self_path: the two k1 equations are dependent (det = " +
                         std::to_string(det) + "); g_ii and the offset cannot be separated");
  }
  SelfPath p;
  p.self_gain = (k1_positive * bn - k1_negative * bp) / det;
  p.offset = (ap * k1_negative - an * k1_positive) / det;
  const double var_p = sigma * sigma / s.pos.ee, var_n = sigma * sigma / s.neg.ee;
  p.self_gain_std_error = std::sqrt(bn * bn * var_p + bp * bp * var_n) / std::abs(det);
  return p;
}

}  // namespace

SelfPath SelfPathFromSignK1(const SelfCalibrationReplay& replay,
                            double k1_positive,
                            double k1_negative,
                            double residual_rms) {
  osc::internal::CheckFinite("self_path", "k1_positive", k1_positive);
  osc::internal::CheckFinite("self_path", "k1_negative", k1_negative);
  osc::internal::CheckNonNegative("self_path", "residual_rms", residual_rms);
  SelfPath p = SolveSign(Replay(replay, true), k1_positive, k1_negative, residual_rms);
  // A negative own path flips the amplifier's sign convention: solve again with it.
  if (p.self_gain < 0) p = SolveSign(Replay(replay, false), k1_positive, k1_negative, residual_rms);
  return p;
}

SelfPath SelfPathFromSingleK1(const SelfCalibrationReplay& replay,
                              double k1,
                              double offset,
                              double residual_rms) {
  osc::internal::CheckFinite("self_path", "k1", k1);
  osc::internal::CheckFinite("self_path", "offset", offset);
  osc::internal::CheckNonNegative("self_path", "residual_rms", residual_rms);
  for (bool positive : {true, false}) {
    const ReplaySums s = Replay(replay, positive);
    if (s.all.count == 0 || s.all.eu == 0.0) {
      throw InputError("self_path: the replayed calibration orbit has no usable emission");
    }
    // k1 = g sum(e u)/sum(e^2) + b sum(e)/sum(e^2).
    const double g = (k1 * s.all.ee - offset * s.all.e) / s.all.eu;
    // var(k1) = sigma^2 / sum(e^2); g = (k1 sum e^2 - b sum e) / sum(e u).
    const double se = residual_rms / std::sqrt(s.all.ee) * s.all.ee / std::abs(s.all.eu);
    if ((g >= 0) == positive) return {g, offset, se};
  }
  throw NumericalError("self_path: no self gain consistent with its own sign for k1 = " +
                       std::to_string(k1));
}

}  // namespace shoal::osc::perception
