#include "oscillators/network.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "common/error.h"
#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/validate.h"
#include "oscillators/random_gains.h"

namespace shoal::osc {

std::string_view ToString(CouplingKind kind) {
  switch (kind) {
    case CouplingKind::kNone:
      return "none";
    case CouplingKind::kPerDipole:
      return "per-dipole";
    case CouplingKind::kMatrix:
      return "matrix";
    case CouplingKind::kNeighbour:
      return "neighbour";
  }
  return "?";
}
std::string_view ToString(Boundary kind) { return kind == Boundary::kRing ? "ring" : "open"; }
std::string_view ToString(UpdateKind kind) {
  switch (kind) {
    case UpdateKind::kSynchronous:
      return "sync";
    case UpdateKind::kAsyncSequential:
      return "async-sequential";
    case UpdateKind::kAsyncRandom:
      return "async-random";
  }
  return "?";
}
CouplingKind ParseCouplingKind(std::string_view name) {
  static constexpr CouplingKind kAll[] = {CouplingKind::kNone, CouplingKind::kPerDipole,
                                          CouplingKind::kMatrix, CouplingKind::kNeighbour};
  return internal::ParseEnum("coupling", name, kAll, &ToString);
}
Boundary ParseBoundary(std::string_view name) {
  static constexpr Boundary kAll[] = {Boundary::kRing, Boundary::kOpenChain};
  return internal::ParseEnum("boundary", name, kAll, &ToString);
}
UpdateKind ParseUpdateKind(std::string_view name) {
  static constexpr UpdateKind kAll[] = {UpdateKind::kSynchronous, UpdateKind::kAsyncSequential,
                                        UpdateKind::kAsyncRandom};
  return internal::ParseEnum("update", name, kAll, &ToString);
}

namespace {
constexpr int kMaxDevices = 1000000;
constexpr int kMaxDelay = 1000000;

void CheckVector(std::string_view where, std::string_view field, const std::vector<double>& v,
                 int m) {
  if (static_cast<int>(v.size()) != m) {
    internal::Fail(where, fmt::format("{}.size()", field), fmt::format("{}", v.size()),
                   fmt::format("num_devices = {}", m));
  }
  for (size_t j = 0; j < v.size(); ++j) {
    internal::CheckFinite(where, fmt::format("{}[{}]", field, j), v[j]);
  }
}
}  // namespace

void NetworkSpec::Validate(std::string_view where) const {
  internal::CheckIntRange(where, "num_devices", num_devices, 1, kMaxDevices);
  const int m = num_devices;
  internal::CheckFinite(where, "alpha", alpha);
  if (!alpha_per_device.empty()) CheckVector(where, "alpha_per_device", alpha_per_device, m);
  switch (coupling) {
    case CouplingKind::kNone:
      break;
    case CouplingKind::kPerDipole:
      if (random_gains) {
        internal::CheckFinite(where, "gain_e", gain_e);
        internal::CheckNonNegative(where, "gain_spread", gain_spread);
      } else {
        CheckVector(where, "gains", gains, m);
      }
      break;
    case CouplingKind::kMatrix:
      if (gain_matrix.rows() != m || gain_matrix.cols() != m) {
        internal::Fail(where, "gain_matrix",
                       fmt::format("{}x{}", gain_matrix.rows(), gain_matrix.cols()),
                       fmt::format("{0}x{0} (num_devices)", m));
      }
      if (!gain_matrix.allFinite()) internal::Fail(where, "gain_matrix", "non-finite entry", "finite");
      break;
    case CouplingKind::kNeighbour:
      internal::CheckFinite(where, "k2", k2);
      break;
  }
  internal::CheckFinite(where, "k3", k3);
  internal::CheckFinite(where, "k4", k4);
  if (mirror.enabled) {
    internal::CheckIntRange(where, "mirror.delay", mirror.delay, 0, kMaxDelay);
    internal::CheckFinite(where, "mirror.gain", mirror.gain);
    internal::CheckIntRange(where, "mirror.on_step", mirror.on_step, 0, INT64_MAX);
    if (mirror.off_step != -1) {
      internal::CheckIntRange(where, "mirror.off_step", mirror.off_step, mirror.on_step, INT64_MAX);
    }
    if (mirror.gains.empty()) {
      if (coupling != CouplingKind::kPerDipole) {
        internal::Fail(where, "mirror.gains", "empty",
                       "m values when coupling is not per-dipole (empty means: use g^j)");
      }
    } else {
      CheckVector(where, "mirror.gains", mirror.gains, m);
    }
  }
  internal::CheckPositive(where, "divergence_threshold", divergence_threshold);
}

bool NetworkSpec::IsValid(std::string* why) const {
  try {
    Validate();
    return true;
  } catch (const InputError& e) {
    if (why != nullptr) *why = e.what();
    return false;
  }
}

NetworkModel::NetworkModel(const NetworkSpec& spec) : spec_(spec) {
  spec_.Validate();
  const int m = spec_.num_devices;
  alphas_ = spec_.alpha_per_device.empty() ? std::vector<double>(static_cast<size_t>(m), spec_.alpha)
                                           : spec_.alpha_per_device;
  if (spec_.coupling == CouplingKind::kPerDipole) {
    gains_ = spec_.random_gains
                 ? RandomGains(m, spec_.gain_e, spec_.gain_spread, spec_.gain_seed)
                 : spec_.gains;
  }
  if (spec_.mirror.enabled) mirror_gains_ = spec_.mirror.gains.empty() ? gains_ : spec_.mirror.gains;
}

NetworkWorkspace::NetworkWorkspace(const NetworkModel& model)
    : x_next(model.num_devices()), coupling(model.num_devices()),
      order(static_cast<size_t>(model.num_devices())) {
  x_next.setZero();
  coupling.setZero();
}

NetworkState MakeInitialState(const NetworkModel& model, const Eigen::VectorXd& x0) {
  if (x0.size() != model.num_devices()) {
    internal::Fail("initial_state", "x0.size()", fmt::format("{}", x0.size()),
                   fmt::format("num_devices = {}", model.num_devices()));
  }
  for (Eigen::Index i = 0; i < x0.size(); ++i) {
    internal::CheckFinite("initial_state", fmt::format("x0[{}]", i), x0[i]);
  }
  NetworkState s;
  s.step = 0;
  s.x = x0;
  s.x_prev1 = x0;  // history x_{-1} = x_{-2} = x_0
  s.x_prev2 = x0;
  s.mirror_history.assign(static_cast<size_t>(model.mirror_history_size()), 0.0);
  s.mirror_head = 0;
  s.mirror_count = 0;
  s.order_rng = Rng(model.spec().update_seed);
  return s;
}

NetworkState MakeInitialState(const NetworkModel& model, double x0) {
  return MakeInitialState(model, Eigen::VectorXd::Constant(model.num_devices(), x0));
}

namespace {

// Coupling term C_i of device i evaluated from the current values in `x` (see network.h).
// `total` is sum_j g^j x^j for kPerDipole (maintained by the caller).
inline double CouplingTerm(const NetworkModel& model, const Eigen::VectorXd& x, int i,
                           double total) {
  const NetworkSpec& s = model.spec();
  const int m = model.num_devices();
  switch (s.coupling) {
    case CouplingKind::kNone:
      return 0.0;
    case CouplingKind::kPerDipole:
      return s.include_self ? total : total - model.gains()[static_cast<size_t>(i)] * x[i];
    case CouplingKind::kMatrix:
      return s.gain_matrix.row(i).dot(x);
    case CouplingKind::kNeighbour:
      if (i + 1 < m) return s.k2 * x[i + 1];
      return s.boundary == Boundary::kRing ? s.k2 * x[0] : 0.0;
  }
  return 0.0;
}

inline double PerDipoleSum(const std::vector<double>& g, const Eigen::VectorXd& x) {
  double sum = 0.0;
  for (size_t j = 0; j < g.size(); ++j) sum += g[j] * x[static_cast<Eigen::Index>(j)];
  return sum;
}

inline bool Bounded(double v, double threshold) { return std::fabs(v) <= threshold; }

}  // namespace

bool Step(const NetworkModel& model, NetworkState& state, NetworkWorkspace& ws) {
  if (!state.outcome.ok()) return false;
  const NetworkSpec& s = model.spec();
  const int m = model.num_devices();
  const int64_t n = state.step;
  const double threshold = s.divergence_threshold;

  // Electrical mirror (eq:coupl12): record S_n = sum_j gt^j x^j_n, return gain * S_{n-gamma}.
  double mirror_term = 0.0;
  if (s.mirror.enabled) {
    const int size = static_cast<int>(state.mirror_history.size());
    if (state.mirror_count > 0) state.mirror_head = (state.mirror_head + 1) % size;
    state.mirror_history[static_cast<size_t>(state.mirror_head)] =
        PerDipoleSum(model.mirror_gains(), state.x);
    ++state.mirror_count;
    if (model.mirror_on(n) && state.mirror_count > s.mirror.delay) {
      const int slot = ((state.mirror_head - s.mirror.delay) % size + size) % size;
      mirror_term = s.mirror.gain * state.mirror_history[static_cast<size_t>(slot)];
    }
  }

  const MapKind map = model.map();
  auto local = [&](int i, double xi, double coupling) {
    double v = EvalMap(map, model.alpha(i), xi) + coupling;
    v += s.k3 * state.x_prev1[i];
    v += s.k4 * state.x_prev2[i];
    if (s.mirror.enabled) v += mirror_term;
    return v;
  };

  if (s.update == UpdateKind::kSynchronous || m == 1) {
    // Every coupling term from x_n before any device updates.
    double total = 0.0;
    if (s.coupling == CouplingKind::kPerDipole) total = PerDipoleSum(model.gains(), state.x);
    if (s.coupling == CouplingKind::kMatrix) ws.coupling.noalias() = s.gain_matrix * state.x;
    for (int i = 0; i < m; ++i) {
      const double c = s.coupling == CouplingKind::kMatrix ? ws.coupling[i]
                                                           : CouplingTerm(model, state.x, i, total);
      ws.x_next[i] = local(i, state.x[i], c);
    }
    for (int i = 0; i < m; ++i) {
      if (!Bounded(ws.x_next[i], threshold)) {
        state.outcome = {RunStatus::kDiverged, n + 1};
        return false;
      }
    }
    state.x_prev2.swap(state.x_prev1);
    state.x_prev1.swap(state.x);
    state.x.swap(ws.x_next);
  } else {
    // One device at a time; later devices see the new values of earlier ones.
    for (int i = 0; i < m; ++i) ws.order[static_cast<size_t>(i)] = i;
    if (s.update == UpdateKind::kAsyncRandom) {
      for (int i = m - 1; i > 0; --i) {  // Fisher-Yates with the state's own stream
        const int j = static_cast<int>(state.order_rng.NextU64() % static_cast<uint64_t>(i + 1));
        std::swap(ws.order[static_cast<size_t>(i)], ws.order[static_cast<size_t>(j)]);
      }
    }
    ws.x_next = state.x;  // keeps x_n for the history (no allocation: same size)
    double total = 0.0;
    if (s.coupling == CouplingKind::kPerDipole) total = PerDipoleSum(model.gains(), state.x);
    for (int k = 0; k < m; ++k) {
      const int i = ws.order[static_cast<size_t>(k)];
      const double v = local(i, state.x[i], CouplingTerm(model, state.x, i, total));
      if (!Bounded(v, threshold)) {
        state.x.swap(ws.x_next);  // restore x_n: the state stays the last bounded one
        state.outcome = {RunStatus::kDiverged, n + 1};
        return false;
      }
      if (s.coupling == CouplingKind::kPerDipole) {
        total += model.gains()[static_cast<size_t>(i)] * (v - state.x[i]);
      }
      state.x[i] = v;
    }
    state.x_prev2.swap(state.x_prev1);
    state.x_prev1.swap(ws.x_next);
  }
  state.step = n + 1;
  return true;
}

RunOutcome Run(const NetworkModel& model, NetworkState& state, NetworkWorkspace& ws,
               int64_t steps) {
  for (int64_t k = 0; k < steps; ++k) {
    if (!Step(model, state, ws)) break;
  }
  return state.outcome;
}

Trajectory Simulate(const NetworkModel& model, NetworkState state, int64_t steps) {
  if (steps < 0) internal::Fail("simulate", "steps", fmt::format("{}", steps), ">= 0");
  Trajectory t;
  t.x.resize(steps + 1, model.num_devices());
  NetworkWorkspace ws(model);
  t.x.row(0) = state.x.transpose();
  int64_t rows = 1;
  for (int64_t k = 0; k < steps; ++k) {
    if (!Step(model, state, ws)) break;
    t.x.row(rows++) = state.x.transpose();
  }
  if (rows < t.x.rows()) t.x.conservativeResize(rows, Eigen::NoChange);
  t.outcome = state.outcome;
  return t;
}

}  // namespace shoal::osc
