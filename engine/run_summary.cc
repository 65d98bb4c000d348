#include "engine/run_summary.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "oscillators/mirror_detector.h"
#include "oscillators/period.h"
#include "oscillators/ratio.h"
#include "oscillators/sync.h"

namespace shoal::engine {
namespace {

// Period 4 needs d2/d1 well above the noise floor of d2/d1 (~1e-3 on hardware signals).
constexpr double kPeriodFourSplit = 5e-2;

}  // namespace

RunSummary Summarise(const RunResult& result) {
  RunSummary out;
  std::vector<int> oscillators;
  for (size_t i = 0; i < result.devices.size(); ++i) {
    const DeviceRecord& r = result.devices[i];
    DeviceSummary s;
    s.name = r.name;
    s.mode = r.mode;
    s.role = r.role;
    if (r.mode == "current") {
      s.impedance_windows = static_cast<long>(r.impedance.size());
      if (!r.impedance.empty()) {
        double sum = 0, sum2 = 0;
        s.impedance_min = s.impedance_max = r.impedance[0];
        for (double z : r.impedance) {
          sum += z;
          sum2 += z * z;
          s.impedance_min = std::min(s.impedance_min, z);
          s.impedance_max = std::max(s.impedance_max, z);
        }
        const double n = static_cast<double>(r.impedance.size());
        s.impedance_mean = sum / n;
        s.impedance_std = std::sqrt(std::max(0.0, sum2 / n - s.impedance_mean * s.impedance_mean));
      }
      out.devices.push_back(s);
      continue;
    }
    s.ticks = static_cast<long>(r.x.size());
    const int w = std::min<int>(kSummaryWindow, static_cast<int>(r.x.size() / 2));
    s.window = w;
    if (w >= 8) {
      std::span<const double> x(r.x.data() + r.x.size() - w, w);
      std::span<const double> rec(r.received.data() + r.received.size() - w, w);
      const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
      s.x_min = *lo;
      s.x_max = *hi;
      const auto [rlo, rhi] = std::minmax_element(rec.begin(), rec.end());
      s.received_min = *rlo;
      s.received_max = *rhi;
      osc::PeriodOptions po;
      po.window = w;
      po.max_period = std::max(1, std::min(64, w / 2));
      po.abs_tolerance = 1e-12;
      po.rel_tolerance = kSummaryRelTolerance;
      const int p = osc::DetectPeriod(x, po);
      if (p > 0) s.period = p;
      s.ratio = osc::PeriodTwoRatio(x, po);
      osc::MirrorDetectorOptions mo;
      mo.repeat_threshold = kSummaryRelTolerance;
      mo.period4_threshold = kPeriodFourSplit;
      const osc::MirrorDetection md = osc::DetectMirror(x, mo);
      s.mirror_verdict = std::string(osc::ToString(md.verdict));
      s.d2_over_d1 = md.d2_over_d1;
      s.d4_over_d1 = md.d4_over_d1;
      if (r.role == "oscillator") oscillators.push_back(static_cast<int>(i));
    }
    out.devices.push_back(s);
  }

  // Synchronisation of the oscillators, rows aligned by tick index.
  if (oscillators.size() >= 2) {
    size_t rows = SIZE_MAX;
    double amplitude = 0;
    for (int i : oscillators) {
      rows = std::min(rows, result.devices[i].x.size());
      for (double v : result.devices[i].x) amplitude = std::max(amplitude, std::abs(v));
    }
    Eigen::MatrixXd traj(rows, oscillators.size());
    for (size_t c = 0; c < oscillators.size(); ++c) {
      const auto& x = result.devices[oscillators[c]].x;
      for (size_t n = 0; n < rows; ++n) traj(n, c) = x[n];
    }
    osc::SyncOptions so;
    so.tolerance = std::max(1e-12, kSummaryRelTolerance * amplitude);
    so.cluster_window = std::min<int64_t>(16, static_cast<int64_t>(rows));
    const osc::SyncResult sr = osc::AnalyzeSync(traj, so);
    SyncSummary& s = out.sync;
    s.devices = static_cast<int>(oscillators.size());
    s.synchronised = sr.synchronised;
    s.clusters = sr.num_clusters;
    for (size_t c = 0; c < oscillators.size(); ++c) {
      s.cluster.push_back(sr.cluster[static_cast<int>(c)]);
      s.names.push_back(result.devices[oscillators[c]].name);
    }
    if (sr.synchronised && sr.sync_step >= 0) {
      double t = 0;
      for (int i : oscillators) t = std::max(t, result.devices[i].tick_time[sr.sync_step]);
      s.sync_time = t;
    }
  }
  return out;
}

}  // namespace shoal::engine
