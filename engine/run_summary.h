#pragma once
/// Analysis of a run's recordings for summary.json: per device the period of x, the ratio
/// x_{n-1}/x_n of period-2 motion (osc::PeriodTwoRatio), amplitudes, mirror verdict
/// (osc::DetectMirror), impedance statistics; across the oscillators the synchronisation time
/// and cluster count (osc::AnalyzeSync on the tick-aligned x series).
///
/// Recorded hardware signals carry noise (through k2 xi^w) and quantisation, so the analysis
/// uses tolerances relative to the amplitude (kSummaryRelTolerance) instead of the
/// oscillators' exact-arithmetic defaults.

#include <optional>
#include <string>
#include <vector>

#include "engine/run_result.h"

namespace shoal::engine {

/// Relative tolerance of period, sync and mirror analysis on recorded signals: the receiver
/// noise (5 mV rms against tens of volts per map unit) perturbs x by ~1e-4 of its amplitude
/// for |k2| <= 1; 1e-2 accepts that and still separates period 2 from period 4 splits (which
/// are O(10 %) of the amplitude in the paper's mirror experiments).
inline constexpr double kSummaryRelTolerance = 1e-2;
/// Longest steady-state window analysed [ticks] (the last ticks of the run): 64 ticks of 2 ms
/// are short against the beat of clocks 0.2 Hz apart (5 s, paper Part 3), whose slow
/// amplitude exchange would otherwise hide the period.
inline constexpr int kSummaryWindow = 64;

struct DeviceSummary {
  std::string name, mode, role;
  long ticks = 0;
  int window = 0;                 ///< ticks analysed
  std::optional<int> period;      ///< smallest period of x over the window (1 = fixed point)
  std::optional<double> ratio;    ///< x_{n-1}/x_n of period-2 motion (high / low)
  double x_max = 0, x_min = 0;    ///< over the window
  double received_max = 0, received_min = 0;
  std::string mirror_verdict;     ///< "period-2" / "period-4" / "other" / "" (too short)
  double d2_over_d1 = 0, d4_over_d1 = 0;
  // Current mode.
  long impedance_windows = 0;
  double impedance_mean = 0, impedance_min = 0, impedance_max = 0, impedance_std = 0;  ///< [Ohm]
};

struct SyncSummary {
  int devices = 0;            ///< oscillators analysed
  bool synchronised = false;
  std::optional<double> sync_time;  ///< [s] first tick from which all agree
  int clusters = 0;
  std::vector<int> cluster;   ///< per analysed device
  std::vector<std::string> names;
};

struct RunSummary {
  std::vector<DeviceSummary> devices;
  SyncSummary sync;
};

/// Analyses `result` (see file comment).
RunSummary Summarise(const RunResult& result);

}  // namespace shoal::engine
