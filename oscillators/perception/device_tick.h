#pragma once
/// One tick of a potential-mode device as its microcontroller sees it: the input of every
/// potential-mode estimator.

namespace shoal::osc::perception {

/// Sample of tick n (paper eq:gen3: xi^o_n = f(x_n) written to the DAC at `time`, xi^w_n read
/// from the ADC read_delay later, then x_{n+1} = f(x_n) + k2 (xi^w_n - k1 xi^o_n)).
struct DeviceTick {
  double time = 0.0;      ///< tick time t_n [s] (DAC written), non-decreasing
  double x = 0.0;         ///< state x_n before the update
  double emitted = 0.0;   ///< xi^o_n as emitted (DAC-quantised) [map units]
  double received = 0.0;  ///< xi^w_n [map units]
};

}  // namespace shoal::osc::perception
