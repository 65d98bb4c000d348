#include "tools/paper_network_options.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace shoal::tools {
namespace {

constexpr int kMaxDevices = 1000000;
constexpr int kMaxMirrorDelay = 1000000;

// Names accepted by --map/--coupling/--boundary/--update, in the form the osc parsers accept.
template <typename Parse>
auto ParseNamed(const char* option, const std::string& value, const char* allowed, Parse parse) {
  try {
    return parse(value);
  } catch (const InputError&) {
    throw InputError(fmt::format("--{} = '{}'; must be one of {}", option, value, allowed));
  }
}

void RequireAll(const char* name, const std::vector<double>& values) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(
          fmt::format("--{} value {} = {}; must be a finite number", name, i + 1, values[i]));
    }
  }
}

}  // namespace

void RequireFinite(const char* name, double value) {
  if (!std::isfinite(value)) {
    throw InputError(fmt::format("--{} = {}; must be a finite number", name, value));
  }
}

void AddNetworkOptions(CLI::App& app, NetworkArgs& a) {
  app.add_option("--map", a.map, "Local map: transformed | logistic | stray-alpha")
      ->capture_default_str();
  app.add_option("--alpha", a.alpha, "Control parameter alpha")->capture_default_str();
  app.add_option("--m", a.m, "Number of devices [1, 1000000]")->capture_default_str();
  app.add_option("--coupling", a.coupling, "Coupling: none | per-dipole | matrix | neighbour")
      ->capture_default_str();
  app.add_option("--gains", a.gains, "Per-dipole gains g^j, m values (per-dipole coupling)")
      ->delimiter(',');
  app.add_flag("--random-gains", a.random_gains,
               "Per-dipole gains g^j = e - U[0, spread) (eq:couplingTermRandom)");
  app.add_option("--gain-e", a.gain_e, "e of the random gains")->capture_default_str();
  app.add_option("--gain-spread", a.gain_spread, "Spread of Random() in the random gains (>= 0)")
      ->capture_default_str();
  app.add_option("--gain-seed", a.gain_seed, "Seed of the random gains")->capture_default_str();
  app.add_flag("--exclude-self", a.exclude_self,
               "Drop the own term j = i from the per-dipole sum (k1 calibrated)");
  app.add_option("--gain-matrix", a.gain_matrix,
                 "CSV file with the m x m gain matrix G(i, j), emitter j -> receiver i "
                 "(matrix coupling)");
  app.add_option("--k2", a.k2, "One-way neighbour coupling k2 x^{i+1} (neighbour coupling)")
      ->capture_default_str();
  app.add_option("--boundary", a.boundary, "Neighbour boundary: ring | open")
      ->capture_default_str();
  app.add_option("--k3", a.k3, "Delayed feedback k3 x_{n-1}")->capture_default_str();
  app.add_option("--k4", a.k4, "Delayed feedback k4 x_{n-2}")->capture_default_str();
  app.add_flag("--mirror", a.mirror, "Enable the electrical mirror of eq:coupl12");
  app.add_option("--mirror-delay", a.mirror_delay, "Mirror delay gamma [0, 1000000] steps")
      ->capture_default_str();
  app.add_option("--mirror-gain", a.mirror_gain, "Mirror gain (e.g. 2 for 2 sum g~ x_{n-2})")
      ->capture_default_str();
  app.add_option("--mirror-on", a.mirror_on, "First step at which the mirror emits (>= 0)")
      ->capture_default_str();
  app.add_option("--mirror-off", a.mirror_off, "Step at which it stops (-1: never)")
      ->capture_default_str();
  app.add_option("--mirror-gains", a.mirror_gains,
                 "Mirror gains g~^j, m values (default: the per-dipole g^j)")
      ->delimiter(',');
  app.add_option("--update", a.update, "Update order: sync | async-sequential | async-random")
      ->capture_default_str();
  app.add_option("--update-seed", a.update_seed, "Seed of the async-random update order")
      ->capture_default_str();
}

Eigen::MatrixXd ReadGainMatrix(const std::string& path, int m) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("--gain-matrix = '{}'; cannot open the file", path));
  Eigen::MatrixXd g(m, m);
  std::string line;
  int line_no = 0, row = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (row >= m) {
      throw InputError(SourceLocation{path, line_no, static_cast<int>(first) + 1},
                       fmt::format("more than --m = {} rows; the matrix must be m x m", m));
    }
    int col = 0;
    size_t pos = 0;
    while (pos <= line.size()) {
      const size_t comma = line.find(',', pos);
      const std::string cell =
          line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      const int column = static_cast<int>(pos) + 1;
      double v = 0.0;
      size_t used = 0;
      bool ok = true;
      try {
        v = std::stod(cell, &used);
        ok = cell.find_first_not_of(" \t\r", used) == std::string::npos;
      } catch (const std::exception&) {
        ok = false;
      }
      if (!ok || !std::isfinite(v)) {
        throw InputError(SourceLocation{path, line_no, column},
                         fmt::format("gain '{}' is not a finite number", cell));
      }
      if (col >= m) {
        throw InputError(SourceLocation{path, line_no, column},
                         fmt::format("more than --m = {} columns", m));
      }
      g(row, col++) = v;
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (col != m) {
      throw InputError(SourceLocation{path, line_no, 1},
                       fmt::format("{} columns; must be --m = {}", col, m));
    }
    ++row;
  }
  if (row != m) {
    throw InputError(SourceLocation{path, line_no, 0},
                     fmt::format("{} rows; must be --m = {}", row, m));
  }
  return g;
}

osc::NetworkSpec BuildNetworkSpec(const NetworkArgs& a) {
  osc::NetworkSpec s;
  s.map = ParseNamed("map", a.map, "transformed, logistic, stray-alpha", osc::ParseMapKind);
  RequireFinite("alpha", a.alpha);
  s.alpha = a.alpha;
  if (a.m < 1 || a.m > kMaxDevices) {
    throw InputError(fmt::format("--m = {}; must be an integer in [1, {}]", a.m, kMaxDevices));
  }
  s.num_devices = a.m;
  s.coupling = ParseNamed("coupling", a.coupling, "none, per-dipole, matrix, neighbour",
                          osc::ParseCouplingKind);
  const bool per_dipole = s.coupling == osc::CouplingKind::kPerDipole;

  // Per-dipole gains: explicit or random, never both; only with per-dipole coupling.
  RequireAll("gains", a.gains);
  if (!a.gains.empty() && !per_dipole) {
    throw InputError(
        fmt::format("--gains given with --coupling = {}; must be per-dipole", a.coupling));
  }
  if (a.random_gains && !per_dipole) {
    throw InputError(
        fmt::format("--random-gains given with --coupling = {}; must be per-dipole", a.coupling));
  }
  if (per_dipole) {
    if (a.random_gains && !a.gains.empty()) {
      throw InputError("--gains and --random-gains are exclusive; give one of them");
    }
    if (!a.random_gains && a.gains.size() != static_cast<size_t>(a.m)) {
      throw InputError(
          fmt::format("--gains has {} values; must have --m = {} values (or use --random-gains)",
                      a.gains.size(), a.m));
    }
  }
  RequireFinite("gain-e", a.gain_e);
  RequireFinite("gain-spread", a.gain_spread);
  if (a.gain_spread < 0.0) {
    throw InputError(fmt::format("--gain-spread = {}; must be >= 0", a.gain_spread));
  }
  s.gains = a.gains;
  s.random_gains = a.random_gains;
  s.gain_e = a.gain_e;
  s.gain_spread = a.gain_spread;
  s.gain_seed = a.gain_seed;
  if (a.exclude_self && !per_dipole) {
    throw InputError(
        fmt::format("--exclude-self given with --coupling = {}; must be per-dipole", a.coupling));
  }
  s.include_self = !a.exclude_self;

  const bool matrix = s.coupling == osc::CouplingKind::kMatrix;
  if (matrix && a.gain_matrix.empty()) {
    throw InputError("--gain-matrix is required with --coupling = matrix");
  }
  if (!matrix && !a.gain_matrix.empty()) {
    throw InputError(
        fmt::format("--gain-matrix given with --coupling = {}; must be matrix", a.coupling));
  }
  if (matrix) s.gain_matrix = ReadGainMatrix(a.gain_matrix, a.m);

  RequireFinite("k2", a.k2);
  s.k2 = a.k2;
  s.boundary = ParseNamed("boundary", a.boundary, "ring, open", osc::ParseBoundary);
  RequireFinite("k3", a.k3);
  RequireFinite("k4", a.k4);
  s.k3 = a.k3;
  s.k4 = a.k4;

  // Mirror.
  if (a.mirror_delay < 0 || a.mirror_delay > kMaxMirrorDelay) {
    throw InputError(fmt::format("--mirror-delay = {}; must be an integer in [0, {}]",
                                 a.mirror_delay, kMaxMirrorDelay));
  }
  RequireFinite("mirror-gain", a.mirror_gain);
  if (a.mirror_on < 0) {
    throw InputError(fmt::format("--mirror-on = {}; must be >= 0", a.mirror_on));
  }
  if (a.mirror_off != -1 && a.mirror_off <= a.mirror_on) {
    throw InputError(fmt::format("--mirror-off = {}; must be -1 (never) or > --mirror-on = {}",
                                 a.mirror_off, a.mirror_on));
  }
  RequireAll("mirror-gains", a.mirror_gains);
  if (a.mirror) {
    if (a.mirror_gains.empty() && !per_dipole) {
      throw InputError(fmt::format(
          "--mirror without --mirror-gains needs --coupling = per-dipole (got {}); give m "
          "values with --mirror-gains",
          a.coupling));
    }
    if (!a.mirror_gains.empty() && a.mirror_gains.size() != static_cast<size_t>(a.m)) {
      throw InputError(fmt::format("--mirror-gains has {} values; must have --m = {} values",
                                   a.mirror_gains.size(), a.m));
    }
  } else if (!a.mirror_gains.empty()) {
    throw InputError("--mirror-gains given without --mirror");
  }
  s.mirror.enabled = a.mirror;
  s.mirror.delay = a.mirror_delay;
  s.mirror.gain = a.mirror_gain;
  s.mirror.on_step = a.mirror_on;
  s.mirror.off_step = a.mirror_off;
  s.mirror.gains = a.mirror_gains;

  s.update =
      ParseNamed("update", a.update, "sync, async-sequential, async-random", osc::ParseUpdateKind);
  s.update_seed = a.update_seed;

  // Backstop: the library's own validation (names the spec field).
  std::string why;
  if (!s.IsValid(&why)) throw InputError("model options: " + why);
  return s;
}

}  // namespace shoal::tools
