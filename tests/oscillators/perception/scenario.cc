#include "tests/oscillators/perception/scenario.h"

#include <algorithm>
#include <cmath>

#include "common/random.h"
#include "oscillators/perception/self_path.h"

namespace shoal::testbed {

using osc::perception::CouplingEstimate;
using osc::perception::CouplingEstimatorModel;
using osc::perception::CouplingEstimatorSpec;
using osc::perception::CouplingEstimatorState;
using osc::perception::RatioEstimate;
using osc::perception::RatioEstimatorSpec;
using osc::perception::RatioEstimatorState;

double GroupOutcome::max_error() const {
  double e = 0;
  for (const DeviceOutcome& d : devices) e = std::max(e, d.mean_rel_error);
  return e;
}
double GroupOutcome::mean_error() const {
  double e = 0;
  for (const DeviceOutcome& d : devices) e += d.mean_rel_error;
  return devices.empty() ? 0.0 : e / static_cast<double>(devices.size());
}
double GroupOutcome::max_error_ratio() const {
  double e = 0;
  for (const DeviceOutcome& d : devices) e = std::max(e, d.mean_rel_error_ratio);
  return e;
}

Eigen::MatrixXd ScenarioGains(const GroupScenario& s) {
  const int columns = s.columns > 0 ? s.columns : static_cast<int>(std::ceil(std::sqrt(s.m)));
  Eigen::MatrixXd g = DipoleSheetGains(GridPositions(s.m, columns, s.spacing, s.row_spacing),
                                       s.self_gain, s.g_near, s.r_near);
  if (s.uniform_gain != 0.0) {
    for (int i = 0; i < s.m; ++i) {
      for (int j = 0; j < s.m; ++j) g(i, j) = i == j ? s.self_gain : s.uniform_gain;
    }
  } else if (s.equal_row_sums && s.m > 1) {
    // Same partners' sum for every device: shift each row's off-diagonal entries equally.
    double mean = 0;
    for (int i = 0; i < s.m; ++i) mean += g.row(i).sum() - g(i, i);
    mean /= s.m;
    for (int i = 0; i < s.m; ++i) {
      const double shift = (mean - (g.row(i).sum() - g(i, i))) / (s.m - 1);
      for (int j = 0; j < s.m; ++j) {
        if (j != i) g(i, j) += shift;
      }
    }
  }
  return g;
}

TestbedSpec ScenarioSpec(const GroupScenario& s) {
  TestbedSpec spec;
  Rng rng(StreamSeed(s.seed, {7}));
  for (int i = 0; i < s.m; ++i) {
    TestbedDevice d = s.ideal_chain ? IdealDevice(s.k2) : DefaultDevice(s.k2);
    if (!s.ideal_chain || s.ideal_chain_noise) d.noise_sigma = s.noise;
    if (s.ideal_adc) d.hw.receiver.adc_bits = 0;
    d.start_time = rng.Uniform(0.0, 1.0) * s.phase_spread * d.period;
    d.x0 = 0.1 - rng.Uniform(0.0, 1.0) * s.x0_spread;
    spec.devices.push_back(d);
  }
  spec.g = ScenarioGains(s);
  spec.seed = s.seed;
  return spec;
}

CouplingEstimatorSpec EstimatorFor(const Testbed& tb,
                                   int i,
                                   osc::perception::PartnerTiming timing,
                                   double horizon) {
  CouplingEstimatorSpec es;
  es.receiver = tb.ReplicaSpec(i);
  const osc::perception::SelfPath p = osc::perception::SelfPathFromSignK1(
      tb.Replay(i), tb.calibration(i).k1_positive, tb.calibration(i).k1_negative,
      tb.calibration(i).residual_rms);
  es.self_gain = p.self_gain;
  es.self_gain_std_error = p.self_gain_std_error;
  es.partner_timing = timing;
  es.horizon = horizon;
  return es;
}

GroupOutcome RunGroup(const GroupScenario& s) {
  const TestbedSpec spec = ScenarioSpec(s);
  const Eigen::MatrixXd& tb_gains = spec.g;
  Testbed tb(spec);
  const int m = tb.num_devices();
  std::vector<CouplingEstimatorModel> models;
  std::vector<CouplingEstimatorState> states(m);
  std::vector<RatioEstimatorSpec> ratio_specs(m);
  std::vector<RatioEstimatorState> ratio_states(m);
  for (int i = 0; i < m; ++i) {
    models.emplace_back(EstimatorFor(tb, i, s.timing, s.horizon));
    ratio_specs[i].form = osc::perception::SyncCouplingForm::kEmission;
    ratio_specs[i].alpha = 3.1;
    ratio_specs[i].k2 = s.k2;
  }
  GroupOutcome out;
  out.devices.resize(m);
  std::vector<int> count(m, 0);
  std::vector<double> last_x(m, 0.0), prev_x(m, 0.0);
  tb.Run(s.duration, [&](const TestbedTick& t) {
    const int i = t.device;
    DeviceOutcome& d = out.devices[i];
    StepCouplingEstimator(models[i], states[i], t.sample);
    osc::perception::StepRatioEstimator(ratio_specs[i], ratio_states[i], t.sample.x);
    if (t.sample.time < s.duration / 2) return;
    const CouplingEstimate e = ReadCouplingEstimator(models[i], states[i]);
    const RatioEstimate r = osc::perception::ReadRatioEstimator(ratio_specs[i], ratio_states[i]);
    const double scale = std::abs(t.coupling_sum);
    if (count[i] == 0) {
      d.mean_rel_error = d.mean_rel_error_ratio = 0.0;
      d.abs_scale = 0.0;
      for (int j = 0; j < m; ++j) d.abs_scale += j == i ? 0.0 : std::abs(tb_gains(i, j));
    }
    d.mean_abs_error += e.valid ? std::abs(e.coupling_sum - t.coupling_sum) : d.abs_scale;
    d.mean_rel_error += e.valid ? std::abs(e.coupling_sum - t.coupling_sum) / scale : 1.0;
    d.mean_rel_error_ratio += r.valid ? std::abs(r.coupling_sum - t.coupling_sum) / scale : 1.0;
    d.ratio_valid += r.valid ? 1.0 : 0.0;
    ++count[i];
    d.truth = t.coupling_sum;
    d.final_estimate = e.coupling_sum;
    d.final_std_error = e.std_error;
    d.final_fit_std_error = e.fit_std_error;
    d.valid_at_end = e.valid;
    d.final_ratio_estimate = r.coupling_sum;
    prev_x[i] = last_x[i];
    last_x[i] = t.sample.x;
    d.amplitude = 0.5 * std::abs(last_x[i] - prev_x[i]);
  });
  for (int i = 0; i < m; ++i) {
    if (count[i] == 0) continue;
    out.devices[i].mean_rel_error /= count[i];
    out.devices[i].mean_rel_error_ratio /= count[i];
    out.devices[i].mean_abs_error /= count[i];
    out.devices[i].ratio_valid /= count[i];
  }
  return out;
}

}  // namespace shoal::testbed
