#pragma once
/// Networks of m discrete-time oscillators with the paper's coupling, delayed feedback and
/// electrical mirror, iterated in synchronous or asynchronous order (Sec. II).
///
/// One step maps the state at time n to n+1. For device i (0-based):
///
///   x^i_{n+1} = F_i(x^i_n) + C_i(x_n) + k3 x^i_{n-1} + k4 x^i_{n-2} + M_n
///
/// - F_i: the local map (map.h) with alpha_i (eq:transformedSystem by default).
/// - C_i, by CouplingKind:
///   - kNone:      0.
///   - kPerDipole: sum_j g^j x^j_n (eq:coupl121); the sum runs over ALL j including j = i,
///                 as printed; `include_self = false` drops the j = i term. O(m) per step:
///                 the sum is formed once and the own term subtracted per device.
///   - kMatrix:    sum_j G(i, j) x^j_n (full gain matrix, emitter j -> receiver i). O(m^2).
///   - kNeighbour: k2 x^{i+1}_n (one-way coupling of Sec. II-B, eq:couplSecond). Boundary:
///                 kRing uses x^0 for the last device; kOpenChain gives the last device no
///                 coupling term.
/// - k3, k4: delayed self-feedback k3 x_{n-1} + k4 x_{n-2} (eq:coupledSystemDF,
///   eq:delayed3eqs; the three printed readings of that family are MapKind kTransformed,
///   kStrayAlpha and kLogistic, see delayed.h).
/// - M_n: the electrical mirror (eq:coupl12). The mirror records the common signal
///   S_n = sum_j gt^j x^j_n every step and, while switched on (on_step <= n < off_step),
///   returns gain * S_{n-gamma} (0 while n - gamma < 0). Examples: the mirror device that
///   "returns -x_{n-1}" for one oscillator is gamma = 1, gain = -1, gains = {1};
///   "2 sum gt^j x^j_{n-2}" (fig:CollMirror) is gamma = 2, gain = 2, gains = g^j.
///
/// Update order (UpdateKind):
/// - kSynchronous: every coupling and mirror term is evaluated from x_n before any device
///   updates (the paper's numerics, Sec. II-B).
/// - kAsyncSequential: devices update one at a time in index order 0..m-1; device i sees the
///   already-updated x^j_{n+1} of devices updated before it in this step (Gauss-Seidel).
/// - kAsyncRandom: as kAsyncSequential, but a fresh random order each step drawn from the
///   state's Rng (seeded by `update_seed`).
/// The delayed terms x_{n-1}, x_{n-2} and the mirror's S_{n-gamma} are the device's values
/// from previous steps in every order.
///
/// Divergence: when any |x^i| exceeds `divergence_threshold` or is not finite after a step,
/// the state is frozen and reports RunStatus::kDiverged with that step (never NaN outputs).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/random.h"
#include "oscillators/map.h"
#include "oscillators/status.h"

namespace shoal::osc {

/// How devices are coupled (see file comment).
enum class CouplingKind { kNone, kPerDipole, kMatrix, kNeighbour };
/// Boundary of the one-way neighbour coupling.
enum class Boundary { kRing, kOpenChain };
/// Order in which devices update within a step.
enum class UpdateKind { kSynchronous, kAsyncSequential, kAsyncRandom };

std::string_view ToString(CouplingKind kind);  ///< "none" / "per-dipole" / "matrix" / "neighbour"
std::string_view ToString(Boundary kind);      ///< "ring" / "open"
std::string_view ToString(UpdateKind kind);    ///< "sync" / "async-sequential" / "async-random"
/// Inverses of ToString; throw shoal::InputError naming the value and the allowed names.
CouplingKind ParseCouplingKind(std::string_view name);
Boundary ParseBoundary(std::string_view name);
UpdateKind ParseUpdateKind(std::string_view name);

/// The electrical mirror of eq:coupl12 (see file comment).
struct MirrorSpec {
  bool enabled = false;       ///< false: no mirror term at all
  int delay = 1;              ///< gamma >= 0 [steps]
  double gain = 1.0;          ///< multiplies the stored common signal
  int64_t on_step = 0;        ///< first step n at which the mirror emits (>= 0)
  int64_t off_step = -1;      ///< first step at which it stops again; -1 = never
  /// gt^j, one per device. Empty: use the per-dipole gains g^j (only valid with kPerDipole).
  std::vector<double> gains;
};

/// Everything that defines a network. Plain fields so that sweeps can set them (sweep.h).
struct NetworkSpec {
  int num_devices = 1;                     ///< m >= 1
  MapKind map = MapKind::kTransformed;     ///< local map of every device
  double alpha = 3.1;                      ///< control parameter, finite
  std::vector<double> alpha_per_device;    ///< empty, or m values overriding `alpha`

  CouplingKind coupling = CouplingKind::kNone;
  /// kPerDipole: g^j, m values. Ignored when `random_gains` is true.
  std::vector<double> gains;
  /// kPerDipole: draw g^j = e - U[0, spread) (eq:couplingTermRandom) from `gain_seed`.
  bool random_gains = false;
  double gain_e = -0.01;                   ///< e of eq:couplingTermRandom
  double gain_spread = 3e-3;               ///< spread of Random(), >= 0
  uint64_t gain_seed = 0;                  ///< seed of the random gains
  bool include_self = true;                ///< kPerDipole: keep the j = i term of the sum
  Eigen::MatrixXd gain_matrix;             ///< kMatrix: m x m, G(i, j) emitter j -> receiver i
  double k2 = 0.0;                         ///< kNeighbour: coupling coefficient
  Boundary boundary = Boundary::kRing;     ///< kNeighbour: boundary of the chain

  double k3 = 0.0;                         ///< coefficient of x_{n-1}
  double k4 = 0.0;                         ///< coefficient of x_{n-2}
  MirrorSpec mirror;                       ///< electrical mirror

  UpdateKind update = UpdateKind::kSynchronous;
  uint64_t update_seed = 0;                ///< kAsyncRandom: seed of the update order

  double divergence_threshold = kDefaultDivergenceThreshold;  ///< > 0

  /// Throws shoal::InputError "<where>.<field> = <value>; must be <range>" on the first
  /// invalid field.
  void Validate(std::string_view where = "network") const;
  /// Non-throwing form: false and the message in *why (may be null) when invalid.
  bool IsValid(std::string* why = nullptr) const;
};

/// Validated, immutable network with resolved per-device alphas and gains.
class NetworkModel {
 public:
  /// Validates `spec` (throws shoal::InputError) and resolves random gains.
  explicit NetworkModel(const NetworkSpec& spec);

  const NetworkSpec& spec() const { return spec_; }
  int num_devices() const { return spec_.num_devices; }
  MapKind map() const { return spec_.map; }
  /// alpha of device i.
  double alpha(int i) const { return alphas_[static_cast<size_t>(i)]; }
  const std::vector<double>& alphas() const { return alphas_; }
  /// Resolved per-dipole gains g^j (kPerDipole; empty otherwise).
  const std::vector<double>& gains() const { return gains_; }
  /// Resolved mirror gains gt^j (empty when the mirror is disabled).
  const std::vector<double>& mirror_gains() const { return mirror_gains_; }
  /// Length of the mirror's history ring (gamma + 1), 0 without mirror.
  int mirror_history_size() const { return spec_.mirror.enabled ? spec_.mirror.delay + 1 : 0; }
  /// True when the mirror emits at step n.
  bool mirror_on(int64_t n) const {
    return spec_.mirror.enabled && n >= spec_.mirror.on_step &&
           (spec_.mirror.off_step < 0 || n < spec_.mirror.off_step);
  }

 private:
  NetworkSpec spec_;
  std::vector<double> alphas_;
  std::vector<double> gains_;
  std::vector<double> mirror_gains_;
};

/// What changes every step. Small and copyable.
struct NetworkState {
  int64_t step = 0;             ///< n
  Eigen::VectorXd x;            ///< x_n, m values
  Eigen::VectorXd x_prev1;      ///< x_{n-1}
  Eigen::VectorXd x_prev2;      ///< x_{n-2}
  std::vector<double> mirror_history;  ///< S_{n-k} at slot (head - k) mod size; gamma+1 slots
  int mirror_head = 0;          ///< slot of S_n once recorded for step n
  int64_t mirror_count = 0;     ///< how many S values were recorded so far
  Rng order_rng{0};             ///< kAsyncRandom order stream
  RunOutcome outcome;           ///< kDiverged freezes the state
};

/// Scratch of Step (no allocation per step).
struct NetworkWorkspace {
  Eigen::VectorXd x_next;    ///< m values
  Eigen::VectorXd coupling;  ///< m values (matrix coupling G x_n)
  std::vector<int> order;    ///< m device indices
  /// Sized for `model`.
  explicit NetworkWorkspace(const NetworkModel& model);
};

/// State at n = 0 with x_0 = x0 (m values) and history x_{-1} = x_{-2} = x0; the mirror
/// history is empty (its term is 0 until gamma values were recorded). Throws InputError on a
/// wrong size or non-finite value.
NetworkState MakeInitialState(const NetworkModel& model, const Eigen::VectorXd& x0);
/// Same with every device at x0.
NetworkState MakeInitialState(const NetworkModel& model, double x0);

/// Advances `state` by one step in place (see file comment). A diverged state is left
/// unchanged. Returns false when the state is (or became) diverged.
bool Step(const NetworkModel& model, NetworkState& state, NetworkWorkspace& ws);

/// Advances `steps` steps (stops early on divergence) and returns the outcome.
RunOutcome Run(const NetworkModel& model, NetworkState& state, NetworkWorkspace& ws,
               int64_t steps);

/// A recorded orbit.
struct Trajectory {
  /// Row n = x_n for n = 0..rows-1 (rows = steps + 1, or up to the last finite state before
  /// divergence). Columns: devices.
  Eigen::MatrixXd x;
  RunOutcome outcome;
};

/// Iterates from `state` for `steps` steps and records every state (including the start).
Trajectory Simulate(const NetworkModel& model, NetworkState state, int64_t steps);

}  // namespace shoal::osc
