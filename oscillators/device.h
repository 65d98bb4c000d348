#pragma once
/// One oscillating device (eq:gen2, eq:gen3, eq:coupledSystem) with its self-compensation k1.
///
///   emitted  xi^o_n = f(x_n)
///   x_{n+1}  = f(x_n) + k2 (xi^w_n - k1(xi^o_n) xi^o_n)
///
/// xi^w_n is what the receiving electrodes read (own signal plus every other emitter). k1
/// cancels the own signal (eq:balancing condition). The paper measures a sign-dependent k1
/// (k1 = 0.13 for positive and 0.03 for negative values, Part 2) caused by asymmetric
/// amplifier gain; we key k1 on the sign of the emitted value xi^o (the quantity that passes
/// through the amplifier; with k2 = 0, xi^o_n = x_{n+1}, so this is the sign of x the paper's
/// DAC holds). Two strategies from Part 2:
/// - limit the working region of x (calibration is valid only there): `working_lo/hi` clamp
///   x_{n+1} into the calibrated region;
/// - a look-up table k1(xi^o), linear interpolation, constant beyond the ends.
/// k2 = 0 is the paper's first strategy (the device ignores the water).

#include <limits>
#include <string_view>
#include <vector>

#include "oscillators/map.h"

namespace shoal::osc {

/// How k1 depends on the emitted value.
enum class K1Strategy {
  kConstant,       ///< k1 everywhere
  kSignDependent,  ///< k1_positive for xi^o >= 0, k1_negative for xi^o < 0
  kLookupTable,    ///< interpolated from (table_emitted, table_k1)
};
std::string_view ToString(K1Strategy strategy);  ///< "constant" / "sign" / "table"
K1Strategy ParseK1Strategy(std::string_view name);  ///< throws shoal::InputError

/// The self-compensation coefficient k1 as a function of the emitted value.
struct K1Compensation {
  K1Strategy strategy = K1Strategy::kConstant;
  double k1 = 0.0;                   ///< kConstant
  double k1_positive = 0.0;          ///< kSignDependent, xi^o >= 0
  double k1_negative = 0.0;          ///< kSignDependent, xi^o < 0
  std::vector<double> table_emitted; ///< kLookupTable: strictly increasing xi^o nodes
  std::vector<double> table_k1;      ///< kLookupTable: k1 at the nodes (same size, >= 1)
  double working_lo = -std::numeric_limits<double>::infinity();  ///< working region of x
  double working_hi = std::numeric_limits<double>::infinity();
  /// k1 for an emitted value.
  double Evaluate(double emitted) const;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "k1") const;
};

/// Parameters of one oscillating device.
struct DeviceSpec {
  MapKind map = MapKind::kTransformed;
  double alpha = 3.1;        ///< finite
  double k2 = 0.0;           ///< weight of the compensated received signal, finite
  K1Compensation k1;         ///< self-compensation
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "device") const;
};

/// xi^o = f(x).
inline double DeviceEmission(const DeviceSpec& d, double x) { return EvalMap(d.map, d.alpha, x); }

/// x_{n+1} from x_n and the received signal (eq:gen3), clamped to the working region.
double DeviceUpdate(const DeviceSpec& device, double x, double received);
/// Same with the emitted value given (e.g. DAC-quantised f(x)); the k1 term uses `emitted`,
/// the map term uses the exact f(x_n).
double DeviceUpdate(const DeviceSpec& device, double x, double emitted, double received);

}  // namespace shoal::osc
