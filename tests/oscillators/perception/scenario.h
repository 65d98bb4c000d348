#pragma once
/// Scenarios shared by the perception tests and the accuracy study (perception_study.cc): a
/// static group of potential-mode devices on a grid with dipole-sheet gains
/// (testbed_defaults.h), the estimators of every device run on its own samples, and the error
/// of each against the testbed's truth.

#include <cstdint>
#include <vector>

#include "oscillators/perception/coupling_estimator.h"
#include "oscillators/perception/ratio_estimator.h"
#include "tests/oscillators/perception/testbed_defaults.h"

namespace shoal::testbed {

struct GroupScenario {
  int m = 6;                    ///< devices
  int columns = 3;              ///< grid columns (0: ceil(sqrt(m)))
  double spacing = 0.15;        ///< [m] between columns
  double row_spacing = 0.12;    ///< [m] between rows (!= spacing: no pair at 45 deg, where g = 0)
  double self_gain = 1.16;      ///< g_ii (a 2D tank device with the engine's default electrodes)
  double g_near = 0.05;         ///< partner gain scale at r_near (DipoleSheetGains)
  double r_near = 0.15;         ///< [m]
  bool equal_row_sums = false;  ///< replace g by a matrix with every row sum = mean row sum
  /// Non-zero: every partner gain g_ij = uniform_gain (all-to-all, equal: G = (m - 1) g).
  double uniform_gain = 0.0;
  double k2 = 0.7;
  double noise = 0.005;            ///< receiver noise [V]
  bool ideal_chain = false;        ///< no high-pass, offset, noise, ADC rounding
  bool ideal_adc = false;          ///< no ADC rounding (the rest of the chain kept)
  bool ideal_chain_noise = false;  ///< with ideal_chain: keep `noise` (and the ADC rounding off)
  double phase_spread = 0.0;       ///< start phases uniform in [0, phase_spread) periods
  double x0_spread = 0.0;          ///< x0 uniform in [0.1 - x0_spread, 0.1]
  double duration = 2.0;           ///< [s]
  uint64_t seed = 1;
  osc::perception::PartnerTiming timing = osc::perception::PartnerTiming::kAligned;
  double horizon = 256.0;  ///< estimator memory [ticks]
};

struct DeviceOutcome {
  double truth = 0.0;                 ///< G_i (constant: static group)
  double mean_rel_error = 1.0;        ///< coupling estimator, second half (invalid ticks count 1)
  double mean_rel_error_ratio = 1.0;  ///< ratio estimator (kEmission), second half
  double ratio_valid = 0.0;           ///< fraction of second-half ticks the ratio was valid
  double final_estimate = 0.0;        ///< coupling estimator at the end
  double final_std_error = 0.0;       ///< its reported standard error (fit and calibration)
  double final_fit_std_error = 0.0;   ///< the fit's part (Cramer-Rao of the fit)
  double final_ratio_estimate = 0.0;
  double amplitude = 0.0;       ///< half peak-to-peak of x at the end
  bool valid_at_end = false;    ///< the coupling estimate was valid at the last tick
  double abs_scale = 0.0;       ///< sum_{j != i} abs(g_ij)
  double mean_abs_error = 0.0;  ///< mean abs(G_hat - G), second half (invalid: abs_scale)
};

struct GroupOutcome {
  std::vector<DeviceOutcome> devices;
  double max_error() const;   ///< max over devices of mean_rel_error
  double mean_error() const;  ///< mean over devices
  double max_error_ratio() const;
};

/// The gain matrix of the scenario.
Eigen::MatrixXd ScenarioGains(const GroupScenario& s);
/// The testbed spec of the scenario.
TestbedSpec ScenarioSpec(const GroupScenario& s);
/// Runs the scenario with both estimators on every device.
GroupOutcome RunGroup(const GroupScenario& s);

/// The coupling estimator of device i as the device sets it up from its own calibration.
osc::perception::CouplingEstimatorSpec EstimatorFor(const Testbed& tb,
                                                    int i,
                                                    osc::perception::PartnerTiming timing,
                                                    double horizon = 256.0);

}  // namespace shoal::testbed
