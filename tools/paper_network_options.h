#pragma once
/// Command-line description of one of the paper's models (single map, network with
/// per-dipole or matrix gains, one-way neighbour coupling, delayed feedback, electrical
/// mirror), shared by `shoal orbit` and `shoal bifurcation`.
///
/// Every option is validated with its own name: a bad value throws shoal::InputError
/// "--<option> = <value>; must be <allowed range>" (exit code 2).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "oscillators/network.h"

namespace shoal::tools {

/// Raw option values as parsed by CLI11 (validated by BuildNetworkSpec).
struct NetworkArgs {
  std::string map = "transformed";  ///< transformed | logistic | stray-alpha
  double alpha = 3.1;
  int m = 1;                      ///< number of devices
  std::string coupling = "none";  ///< none | per-dipole | matrix | neighbour
  std::vector<double> gains;      ///< per-dipole g^j (m values)
  bool random_gains = false;      ///< g^j = e - U[0, spread)
  double gain_e = -0.01;
  double gain_spread = 3e-3;
  uint64_t gain_seed = 0;
  bool exclude_self = false;      ///< drop the j = i term of the per-dipole sum
  std::string gain_matrix;        ///< CSV file with m rows of m gains G(i, j)
  double k2 = 0.0;                ///< neighbour coupling
  std::string boundary = "ring";  ///< ring | open
  double k3 = 0.0;
  double k4 = 0.0;
  bool mirror = false;
  int mirror_delay = 1;  ///< gamma [steps]
  double mirror_gain = 1.0;
  int64_t mirror_on = 0;
  int64_t mirror_off = -1;
  std::vector<double> mirror_gains;  ///< gt^j (m values); empty: the per-dipole g^j
  std::string update = "sync";       ///< sync | async-sequential | async-random
  uint64_t update_seed = 0;
};

/// Adds the model options (--map, --alpha, --m, --coupling, --gains, --random-gains, --gain-e,
/// --gain-spread, --gain-seed, --exclude-self, --gain-matrix, --k2, --boundary, --k3, --k4,
/// --mirror, --mirror-delay, --mirror-gain, --mirror-on, --mirror-off, --mirror-gains,
/// --update, --update-seed) bound to `args`, which must outlive `app`.
void AddNetworkOptions(CLI::App& app, NetworkArgs& args);

/// Validates every option and builds the spec. Reads --gain-matrix (errors cite
/// "file:line:col"). Throws shoal::InputError naming the option, the value and the allowed
/// range.
osc::NetworkSpec BuildNetworkSpec(const NetworkArgs& args);

/// Throws InputError "--<name> = <value>; must be a finite number" unless `value` is finite.
void RequireFinite(const char* name, double value);

/// Parses a CSV matrix of `m` rows x `m` finite numbers (comma separated, '#' comments and
/// blank lines skipped). Throws InputError citing "path:line:col".
Eigen::MatrixXd ReadGainMatrix(const std::string& path, int m);

}  // namespace shoal::tools
