#include "oscillators/perception/device_perception.h"

#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"
#include "oscillators/perception/neighbour_count.h"

namespace shoal::osc::perception {

void DevicePerceptionSpec::Validate(std::string_view where) const {
  const std::string w(where);
  osc::internal::CheckFinite(where, "alpha", alpha);
  osc::internal::CheckFinite(where, "k2", k2);
  receiver.Validate(w + ".receiver");
  osc::internal::CheckFinite(where, "k1_positive", k1_positive);
  osc::internal::CheckFinite(where, "k1_negative", k1_negative);
  osc::internal::CheckFinite(where, "known_offset", known_offset);
  osc::internal::CheckNonNegative(where, "calibration_residual_rms", calibration_residual_rms);
  osc::internal::CheckFinite(where, "gain_per_neighbour", gain_per_neighbour);
  osc::internal::CheckNonNegative(where, "gain_spread", gain_spread);
  ratio_tracker.Validate(w + ".ratio_tracker");
  change.Validate(w + ".change");
}

namespace {
SelfPath RecoverSelfPath(const DevicePerceptionSpec& s) {
  s.Validate();
  SelfCalibrationReplay replay = s.calibration;
  replay.receiver = s.receiver;
  replay.alpha = s.alpha;
  return s.single_k1
             ? SelfPathFromSingleK1(replay, s.k1_positive, s.known_offset,
                                    s.calibration_residual_rms)
             : SelfPathFromSignK1(replay, s.k1_positive, s.k1_negative, s.calibration_residual_rms);
}
BeatAnalyzerSpec BeatSpecFor(const DevicePerceptionSpec& s) {
  BeatAnalyzerSpec b = s.beat;
  b.receiver = s.receiver;
  return b;
}
}  // namespace

CouplingEstimatorSpec DevicePerceptionModel::CouplingSpecFor(const DevicePerceptionSpec& spec,
                                                             const SelfPath& p) {
  CouplingEstimatorSpec c = spec.coupling;
  c.receiver = spec.receiver;
  c.self_gain = p.self_gain;
  c.self_gain_std_error = p.self_gain_std_error;
  return c;
}

DevicePerceptionModel::DevicePerceptionModel(const DevicePerceptionSpec& spec)
    : spec_(spec),
      self_path_(RecoverSelfPath(spec)),
      coupling_(CouplingSpecFor(spec, self_path_)),
      beat_(BeatSpecFor(spec)) {
  ratio_.form = SyncCouplingForm::kEmission;
  ratio_.alpha = spec_.alpha;
  ratio_.k2 = spec_.k2;
  ratio_.tracker = spec_.ratio_tracker;
}

DevicePerceptionState MakeDevicePerceptionState(const DevicePerceptionModel& model) {
  DevicePerceptionState s;
  if (model.spec().beats) s.beat = MakeBeatAnalyzerState(model.beat());
  return s;
}

void StepDevicePerception(const DevicePerceptionModel& model,
                          DevicePerceptionState& s,
                          DevicePerceptionWorkspace& ws,
                          const DeviceTick& tick) {
  StepCouplingEstimator(model.coupling(), s.coupling, tick);
  if (model.ratio_enabled()) StepRatioEstimator(model.ratio(), s.ratio, tick.x);
  // The detector learns and watches the same regression, on the ticks the estimator used.
  if (model.spec().detect_changes && s.coupling.last_used) {
    StepChangeDetector(model.spec().change, s.change, tick.time, s.coupling.last_u, tick.received);
  }
  if (model.spec().beats) StepBeatAnalyzer(model.beat(), s.beat, ws.beat, tick);
}

void ReadDevicePerception(const DevicePerceptionModel& model,
                          const DevicePerceptionState& s,
                          std::vector<PerceptionValue>* out) {
  out->clear();
  auto put = [&](std::string_view name, double v, bool valid, int index = -1) {
    out->push_back({name, index, v, valid && std::isfinite(v)});
  };
  const CouplingEstimate c = ReadCouplingEstimator(model.coupling(), s.coupling);
  put("coupling_sum", c.coupling_sum, c.valid);
  put("coupling_sum_std_error", c.std_error, c.valid);
  put("total_gain", c.total_gain, c.valid);
  if (model.ratio_enabled()) {
    const RatioEstimate r = ReadRatioEstimator(model.ratio(), s.ratio);
    put("coupling_sum_ratio", r.coupling_sum, r.valid);
  }
  const DevicePerceptionSpec& spec = model.spec();
  if (spec.gain_per_neighbour != 0.0) {
    const NeighbourEstimate n = NeighboursFromCouplingSum(
        c.coupling_sum, c.std_error, spec.gain_per_neighbour, spec.gain_spread);
    put("neighbours", n.count, c.valid && n.valid);
  } else if (spec.beats) {
    put("neighbours", static_cast<double>(s.beat.lines.size()), s.beat.analysed);
  }
  if (spec.detect_changes) {
    const ChangeDetectorState& d = s.change;
    put("obstacle", d.active ? 1.0 : 0.0, d.baseline);
    put("gain_change", d.last_change, d.baseline && d.alarms > 0 && !d.active);
    const double stat = d.threshold > 0 ? std::max(d.s_plus, d.s_minus) / d.threshold : 0.0;
    put("change_statistic", stat, d.phase == ChangePhase::kArmed);
  }
  if (spec.beats) {
    const BeatAnalyzerState& b = s.beat;
    put("beat_clocks", static_cast<double>(b.lines.size()), b.analysed);
    double sum = 0;
    for (const BeatLine& l : b.lines) sum += l.gain;
    put("beat_coupling_sum", sum, b.analysed);
    // Lines in increasing offset (the analysis keeps them by decreasing amplitude).
    const size_t first = out->size();
    for (const BeatLine& l : b.lines) put("clock_offset", l.offset, true);
    std::sort(
        out->begin() + static_cast<std::ptrdiff_t>(first), out->end(),
        [](const PerceptionValue& a, const PerceptionValue& b) { return a.estimate < b.estimate; });
    for (size_t k = first; k < out->size(); ++k) (*out)[k].index = static_cast<int>(k - first);
  }
}

}  // namespace shoal::osc::perception
