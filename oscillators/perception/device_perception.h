#pragma once
/// Everything one potential-mode device perceives from its own samples, behind one step
/// function: the interface the engine calls once per device tick (docs/perception.md,
/// "Engine interface").
///
///   DevicePerceptionModel model(spec);             // at switch-on, after self-calibration
///   DevicePerceptionState state = MakeDevicePerceptionState(model);
///   DevicePerceptionWorkspace ws(model);
///   per tick: StepDevicePerception(model, state, ws, {t_n, x_n, xi^o_n, xi^w_n});
///   any time: ReadDevicePerception(model, state, &values);   // named estimates
///
/// Quantities (PerceptionValue::quantity), each with `valid` false until it can be given:
/// - "coupling_sum": G_i = sum_{j != i} g_ij (coupling_estimator.h);
/// - "coupling_sum_std_error": its standard error;
/// - "total_gain": T = g_ii + kappa G_i;
/// - "coupling_sum_ratio": G_i from the period-two ratio alone (ratio_estimator.h, the paper's
///   fig:Coll estimator; needs k2 != 0);
/// - "neighbours": the number of other devices, from G_i / gain_per_neighbour when that is
///   given, else from the desynchronisation beats when they are analysed;
/// - "obstacle": 1 while a detected change of T is being re-learnt, 0 while armed and quiet
///   (change_detector.h); "gain_change": the relative change of T at the last re-learning;
///   "change_statistic": max(S+, S-) / h of the CUSUM (an alarm at 1);
/// - with beats (k2 = 0): "beat_clocks" (count), "beat_coupling_sum" (sum of line gains),
///   and "clock_offset" [Hz] with index k = 0, 1, ... per line (increasing offset).
/// Cost per tick: the sum of the parts (~60 flops and <= 3 exp without beats); memory
/// ~0.5 KB, plus the beat ring buffer (window doubles) when beats are on.

#include <string>
#include <string_view>
#include <vector>

#include "oscillators/perception/beat_analyzer.h"
#include "oscillators/perception/change_detector.h"
#include "oscillators/perception/coupling_estimator.h"
#include "oscillators/perception/device_tick.h"
#include "oscillators/perception/ratio_estimator.h"
#include "oscillators/perception/self_path.h"

namespace shoal::osc::perception {

/// What the device knows (its map, its chain, its calibration) and the estimators' settings.
struct DevicePerceptionSpec {
  double alpha = 3.1;  ///< own map parameter
  double k2 = 0.0;     ///< own coupling coefficient
  /// The own chain; also used for the calibration replay and every estimator.
  ReceiverReplicaSpec receiver;
  /// How the self-calibration ran (its `receiver` is replaced by the one above).
  SelfCalibrationReplay calibration;
  /// The fitted k1 per sign (before any k1_offset), from the self-calibration.
  double k1_positive = 0.0, k1_negative = 0.0;
  /// rms of xi^w - k1 xi^o in the calibration (engine SelfCalibrationResult::residual_rms).
  double calibration_residual_rms = 0.0;
  /// A single k1 was fitted (k1_positive holds it): the offset must then be given.
  bool single_k1 = false;
  double known_offset = 0.0;  ///< [map units], single_k1 only
  /// Estimator settings; `coupling.receiver` and `coupling.self_gain` are filled by the model.
  CouplingEstimatorSpec coupling;
  PeriodTwoTrackerSpec ratio_tracker;
  /// Per-neighbour gain for "neighbours" from G (0: not given) and the relative spread of
  /// the individual gains about it.
  double gain_per_neighbour = 0.0;
  double gain_spread = 0.0;
  bool detect_changes = true;
  ChangeDetectorSpec change;
  /// Analyse desynchronisation beats (meaningful with k2 = 0); `beat.receiver` is filled.
  bool beats = false;
  BeatAnalyzerSpec beat;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "perception") const;
};

/// Validated model: the self path recovered from the calibration and every estimator built.
class DevicePerceptionModel {
 public:
  /// Throws InputError (bad spec, calibration orbit without both signs) or NumericalError.
  explicit DevicePerceptionModel(const DevicePerceptionSpec& spec);
  const DevicePerceptionSpec& spec() const { return spec_; }
  const SelfPath& self_path() const { return self_path_; }
  const CouplingEstimatorModel& coupling() const { return coupling_; }
  const RatioEstimatorSpec& ratio() const { return ratio_; }
  bool ratio_enabled() const { return spec_.k2 != 0.0; }
  const BeatAnalyzerModel& beat() const { return beat_; }

 private:
  static CouplingEstimatorSpec CouplingSpecFor(const DevicePerceptionSpec& spec, const SelfPath& p);
  DevicePerceptionSpec spec_;
  SelfPath self_path_;
  CouplingEstimatorModel coupling_;
  RatioEstimatorSpec ratio_;
  BeatAnalyzerModel beat_;
};

struct DevicePerceptionState {
  CouplingEstimatorState coupling;
  RatioEstimatorState ratio;
  ChangeDetectorState change;
  BeatAnalyzerState beat;
};

struct DevicePerceptionWorkspace {
  BeatAnalyzerWorkspace beat;
  explicit DevicePerceptionWorkspace(const DevicePerceptionModel& model) : beat(model.beat()) {}
};

DevicePerceptionState MakeDevicePerceptionState(const DevicePerceptionModel& model);

/// Feeds one tick to every estimator.
void StepDevicePerception(const DevicePerceptionModel& model,
                          DevicePerceptionState& state,
                          DevicePerceptionWorkspace& ws,
                          const DeviceTick& tick);

/// One named estimate. `quantity` points to a static name; a per-line quantity
/// ("clock_offset") has index >= 0 and is written "<quantity>_<index>".
struct PerceptionValue {
  std::string_view quantity;
  int index = -1;
  double estimate = 0.0;
  bool valid = false;
};

/// The estimates now (see file comment), replacing *out's contents (its capacity is reused:
/// no allocation once it has held max_lines + 12 values).
void ReadDevicePerception(const DevicePerceptionModel& model,
                          const DevicePerceptionState& state,
                          std::vector<PerceptionValue>* out);

}  // namespace shoal::osc::perception
