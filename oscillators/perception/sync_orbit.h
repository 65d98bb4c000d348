#pragma once
/// Closed forms of the synchronised period-two orbit (paper Sec. II, eq:coupl121 and
/// eq:coupledSystem), the theory behind the coupling estimators (docs/perception.md).
///
/// When every device of a group moves in phase with the same amplitude, each one iterates a
/// quadratic map through 0,
///
///   x' = b x + a x^2                                              (SyncMap)
///
/// whose coefficients depend on the coupling it receives, c:
/// - kState (eq:coupl121, coupling through the partners' states x^j_n):
///     x' = f(x) + c x,        b = 2 - alpha + c,         a = -alpha,
///   with c = sum_j g^j (the printed sum, j = i included) or sum_{j != i} g_ij (k1 calibrated);
/// - kEmission (eq:coupledSystem as the devices and the engine run it, the partners' emitted
///   values xi^o_j = f(x^j_n) reach the receiver with gains g_ij and k1 cancels the own path):
///     x' = f(x) + c f(x),     b = (1 + c)(2 - alpha),    a = -(1 + c) alpha,
///   with c = k2 G_i, G_i = sum_{j != i} g_ij.
/// f is the transformed map f(x) = x (2 - alpha x - alpha) (eq:transformedSystem).
///
/// Period two of x' = b x + a x^2 (derived in docs/perception.md): the 2-cycle {p, q} solves
/// a^2 x^2 + a (b + 1) x + (b + 1) = 0, so p + q = -(b + 1)/a and p q = (b + 1)/a^2. It is real
/// for (b + 1)(b - 3) > 0 and stable for -1 < F'(p) F'(q) = 4 + 2b - b^2 < 1, i.e. for
/// b in (1 - sqrt 6, -1) (the branch with a < 0 used here) or (3, 1 + sqrt 6). Hence
///
///   R + 1/R = b - 1   for R = p/q,  i.e.  b = R + 1/R + 1,        a = -(1/p + 1/q),
///
/// whatever a is: the ratio x_{n-1}/x_n of fig:Coll fixes the linear coefficient, and the
/// amplitudes fix the quadratic one. Everything here is exact algebra; no iteration.

#include <optional>
#include <string_view>

namespace shoal::osc::perception {

/// Which coupled form of the map the group runs (see file comment).
enum class SyncCouplingForm { kState, kEmission };
std::string_view ToString(SyncCouplingForm form);  ///< "state" / "emission"
/// Inverse of ToString; throws shoal::InputError naming the value and the allowed names.
SyncCouplingForm ParseSyncCouplingForm(std::string_view name);

/// x' = b x + a x^2.
struct QuadraticMap {
  double b = 0.0;  ///< linear coefficient
  double a = 0.0;  ///< quadratic coefficient
};

/// The two values of a period-two orbit, high > low.
struct PeriodTwoPair {
  double high = 0.0;
  double low = 0.0;
  /// The paper's x_{n-1}/x_n taken where x_n is the low value (oscillators/ratio.h): high/low.
  double ratio() const { return high / low; }
};

/// Interval of couplings c [lo, hi] (open at both ends).
struct CouplingInterval {
  double lo = 0.0;
  double hi = 0.0;
  bool Contains(double c) const { return c > lo && c < hi; }
};

/// The synchronised map of a device with transformed-map parameter alpha and coupling c.
QuadraticMap SyncMap(SyncCouplingForm form, double alpha, double c);

/// The 2-cycle of x' = b x + a x^2, or nullopt when it is not real and distinct (a == 0 or
/// (b + 1)(b - 3) <= 0). Stability is not checked (see StablePeriodTwo).
std::optional<PeriodTwoPair> PeriodTwoOrbit(const QuadraticMap& map);

/// True when the 2-cycle exists and is stable: |4 + 2b - b^2| < 1.
bool StablePeriodTwo(const QuadraticMap& map);

/// Multiplier of the 2-cycle, F'(p) F'(q) = 4 + 2b - b^2 (the "second-iterate eigenvalue").
double PeriodTwoMultiplier(const QuadraticMap& map);

/// b = R + 1/R + 1 from the period-two ratio R (either phase: R and 1/R give the same b).
/// R must be finite and non-zero.
double LinearCoefficientFromRatio(double ratio);

/// The unique quadratic map through 0 with the 2-cycle {high, low}: b = h/l + l/h + 1,
/// a = -(1/h + 1/l). Both values must be non-zero and distinct.
QuadraticMap MapFromOrbit(const PeriodTwoPair& orbit);

/// The coupling c that gives the 2-cycle ratio R at the known alpha (ratio only):
/// kState: c = R + 1/R + alpha - 1; kEmission: c = (R + 1/R + 1)/(2 - alpha) - 1
/// (alpha != 2).
double CouplingFromRatio(SyncCouplingForm form, double alpha, double ratio);

/// alpha and c jointly from the orbit's two values (ratio and amplitudes):
/// kState: alpha = -a, c = b - 2 + alpha; kEmission: alpha = 2a/(a - b), c = -a/alpha - 1,
/// with (b, a) = MapFromOrbit(orbit).
struct AlphaAndCoupling {
  double alpha = 0.0;
  double c = 0.0;
};
AlphaAndCoupling AlphaAndCouplingFromOrbit(SyncCouplingForm form, const PeriodTwoPair& orbit);

/// Couplings c for which the synchronised 2-cycle exists and is stable (b in (1 - sqrt 6,
/// -1)) at this alpha: kState (alpha - 1 - sqrt 6, alpha - 3); kEmission
/// ((alpha - 3)/(2 - alpha), (alpha - 1 - sqrt 6)/(2 - alpha)) for alpha > 2 (lo/hi ordered).
/// Requires alpha in (3, 1 + sqrt 6) for kEmission's formulas to describe the branch with the
/// uncoupled device in period two; throws InputError for alpha <= 2 (kEmission).
CouplingInterval StablePeriodTwoCouplings(SyncCouplingForm form, double alpha);

/// dR/dc of the synchronised 2-cycle at coupling c (R = high/low); nullopt outside the
/// period-two range. dR/db = 1 / (1 - 1/R^2), db/dc = 1 (kState) or 2 - alpha (kEmission).
std::optional<double> RatioSensitivity(SyncCouplingForm form, double alpha, double c);

}  // namespace shoal::osc::perception
