#include "oscillators/bifurcation.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "common/random.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

namespace {
constexpr int kLanes = 16;  // items advanced together by the batched kernel
constexpr int64_t kMaxSamples = int64_t{1} << 30;

double ValueAt(const BifurcationSpec& s, int k) {
  if (s.num_values == 1) return s.from;
  return s.from + (s.to - s.from) * static_cast<double>(k) / static_cast<double>(s.num_values - 1);
}

NetworkSpec ItemSpec(const BifurcationSpec& s, int k, int a) {
  NetworkSpec n = s.base;
  SetParameter(n, s.parameter, ValueAt(s, k));
  const auto kk = static_cast<uint64_t>(k), aa = static_cast<uint64_t>(a);
  if (n.random_gains) n.gain_seed = StreamSeed(s.seed, {kk, aa, 1});
  n.update_seed = StreamSeed(s.seed, {kk, aa, 2});
  return n;
}

Eigen::VectorXd ItemInitial(const BifurcationSpec& s, int k, int a, int m) {
  Rng rng(StreamSeed(s.seed, {static_cast<uint64_t>(k), static_cast<uint64_t>(a), 0}));
  Eigen::VectorXd x0(m);
  for (int i = 0; i < m; ++i) x0[i] = s.x0_lo + (s.x0_hi - s.x0_lo) * rng.Uniform();
  return x0;
}

// The batched kernel covers: no mirror, and either one device (any coupling, any order: they
// all reduce to c x) or synchronous per-dipole / uncoupled networks.
bool Batchable(const NetworkSpec& n) {
  if (n.mirror.enabled) return false;
  if (n.num_devices == 1) return true;
  return n.update == UpdateKind::kSynchronous &&
         (n.coupling == CouplingKind::kPerDipole || n.coupling == CouplingKind::kNone);
}

// Per-device gains of the batched kernel: for m = 1 the effective self coefficient c of C = c x;
// for m > 1 the per-dipole g^j (zeros when uncoupled).
std::vector<double> BatchGains(const NetworkModel& model) {
  const NetworkSpec& n = model.spec();
  const int m = model.num_devices();
  if (m == 1) {
    switch (n.coupling) {
      case CouplingKind::kNone:
        return {0.0};
      case CouplingKind::kPerDipole:
        return {n.include_self ? model.gains()[0] : 0.0};
      case CouplingKind::kMatrix:
        return {n.gain_matrix(0, 0)};
      case CouplingKind::kNeighbour:
        return {n.boundary == Boundary::kRing ? n.k2 : 0.0};
    }
  }
  if (n.coupling == CouplingKind::kPerDipole) return model.gains();
  return std::vector<double>(static_cast<size_t>(m), 0.0);
}

struct Block {
  size_t first = 0;  // first item
  int count = 0;     // lanes
};

struct Lanes {
  int m = 0, n = 0;  // devices, lanes
  std::vector<double> alpha, g, x, p1, p2, xn;  // [j * n + l]
  std::vector<double> k3, k4, sum;              // [l]
  std::vector<int64_t> diverged;                // [l], -1 = bounded
};

// One synchronous step of every lane; eq:coupl121 with delayed terms, same operation order as
// network.cc's Step so both paths give identical bits.
template <MapKind kMap, bool kSelf>
bool LaneStep(Lanes& L, double threshold) {
  const int n = L.n, m = L.m;
  double* __restrict sum = L.sum.data();
  const double* __restrict g = L.g.data();
  const double* __restrict x = L.x.data();
  const double* __restrict p1 = L.p1.data();
  const double* __restrict p2 = L.p2.data();
  const double* __restrict alpha = L.alpha.data();
  const double* __restrict k3 = L.k3.data();
  const double* __restrict k4 = L.k4.data();
  double* __restrict xn = L.xn.data();
  for (int l = 0; l < n; ++l) sum[l] = 0.0;
  if (m == 1) {
    for (int l = 0; l < n; ++l) sum[l] = g[l] * x[l];
  } else {
    for (int j = 0; j < m; ++j) {
      for (int l = 0; l < n; ++l) sum[l] += g[j * n + l] * x[j * n + l];
    }
  }
  int bad = 0;
  for (int j = 0; j < m; ++j) {
#pragma omp simd reduction(| : bad)
    for (int l = 0; l < n; ++l) {
      const int q = j * n + l;
      const double c = (kSelf || m == 1) ? sum[l] : sum[l] - g[q] * x[q];
      double v = EvalMap(kMap, alpha[q], x[q]) + c;
      v += k3[l] * p1[q];
      v += k4[l] * p2[q];
      xn[q] = v;
      bad |= !(std::fabs(v) <= threshold);
    }
  }
  return bad != 0;
}

template <MapKind kMap, bool kSelf>
void RunLanes(const BifurcationSpec& s, Lanes& L, const Block& b, BifurcationResult& r) {
  const double threshold = s.base.divergence_threshold;
  const int64_t last = s.transient + s.record - 1;  // index of the last recorded state
  const int n = L.n, m = L.m;
  for (int64_t step = 0;; ++step) {
    if (step >= s.transient) {  // record x_step of the chosen device
      const int64_t r_idx = step - s.transient;
      for (int l = 0; l < n; ++l) {
        if (L.diverged[l] < 0) {
          r.samples[(b.first + l) * static_cast<size_t>(s.record) + r_idx] = L.x[s.device * n + l];
        }
      }
    }
    if (step == last) break;
    if (LaneStep<kMap, kSelf>(L, threshold)) {
      for (int l = 0; l < n; ++l) {
        bool ok = true;
        for (int j = 0; j < m; ++j) ok = ok && std::fabs(L.xn[j * n + l]) <= threshold;
        if (!ok && L.diverged[l] < 0) L.diverged[l] = step + 1;
        if (L.diverged[l] >= 0) {  // frozen at 0 (a fixed point): stays finite, never recorded
          for (int j = 0; j < m; ++j) L.xn[j * n + l] = L.x[j * n + l] = L.p1[j * n + l] = 0.0;
        }
      }
    }
    std::swap(L.p2, L.p1);
    std::swap(L.p1, L.x);
    std::swap(L.x, L.xn);
  }
  for (int l = 0; l < n; ++l) {
    if (L.diverged[l] >= 0) r.outcome[b.first + l] = {RunStatus::kDiverged, L.diverged[l]};
  }
}

void RunBatched(const BifurcationSpec& s, const Block& b, BifurcationResult& r) {
  Lanes L;
  L.n = b.count;
  bool self = true;
  MapKind map = s.base.map;
  for (int l = 0; l < b.count; ++l) {
    const size_t item = b.first + static_cast<size_t>(l);
    const int k = static_cast<int>(item / static_cast<size_t>(s.attempts));
    const int a = static_cast<int>(item % static_cast<size_t>(s.attempts));
    const NetworkModel model(ItemSpec(s, k, a));
    const int m = model.num_devices();
    if (l == 0) {
      L.m = m;
      const size_t size = static_cast<size_t>(m) * static_cast<size_t>(b.count);
      for (auto* v : {&L.alpha, &L.g, &L.x, &L.p1, &L.p2, &L.xn}) v->assign(size, 0.0);
      for (auto* v : {&L.k3, &L.k4, &L.sum}) v->assign(static_cast<size_t>(b.count), 0.0);
      L.diverged.assign(static_cast<size_t>(b.count), -1);
      self = m == 1 || model.spec().include_self || model.spec().coupling == CouplingKind::kNone;
    }
    const std::vector<double> g = BatchGains(model);
    const Eigen::VectorXd x0 = ItemInitial(s, k, a, m);
    for (int j = 0; j < m; ++j) {
      const size_t q = static_cast<size_t>(j * b.count + l);
      L.alpha[q] = model.alpha(j);
      L.g[q] = g[static_cast<size_t>(j)];
      L.x[q] = L.p1[q] = L.p2[q] = x0[j];  // history x_{-1} = x_{-2} = x_0
    }
    L.k3[static_cast<size_t>(l)] = model.spec().k3;
    L.k4[static_cast<size_t>(l)] = model.spec().k4;
  }
  switch (map) {
    case MapKind::kTransformed:
      return self ? RunLanes<MapKind::kTransformed, true>(s, L, b, r)
                  : RunLanes<MapKind::kTransformed, false>(s, L, b, r);
    case MapKind::kLogistic:
      return self ? RunLanes<MapKind::kLogistic, true>(s, L, b, r)
                  : RunLanes<MapKind::kLogistic, false>(s, L, b, r);
    case MapKind::kStrayAlpha:
      return self ? RunLanes<MapKind::kStrayAlpha, true>(s, L, b, r)
                  : RunLanes<MapKind::kStrayAlpha, false>(s, L, b, r);
  }
}

void RunGeneric(const BifurcationSpec& s, size_t item, BifurcationResult& r) {
  const int k = static_cast<int>(item / static_cast<size_t>(s.attempts));
  const int a = static_cast<int>(item % static_cast<size_t>(s.attempts));
  const NetworkModel model(ItemSpec(s, k, a));
  NetworkState state = MakeInitialState(model, ItemInitial(s, k, a, model.num_devices()));
  NetworkWorkspace ws(model);
  if (!Run(model, state, ws, s.transient).ok()) {
    r.outcome[item] = state.outcome;
    return;
  }
  for (int i = 0; i < s.record; ++i) {
    if (i > 0 && !Step(model, state, ws)) {
      r.outcome[item] = state.outcome;
      for (int q = 0; q < s.record; ++q) r.samples[item * static_cast<size_t>(s.record) + q] = 0.0;
      return;
    }
    r.samples[item * static_cast<size_t>(s.record) + i] = state.x[s.device];
  }
}
}  // namespace

void BifurcationSpec::Validate(std::string_view where) const {
  internal::CheckFinite(where, "from", from);
  internal::CheckFinite(where, "to", to);
  internal::CheckIntRange(where, "num_values", num_values, 1, 100000000);
  internal::CheckIntRange(where, "attempts", attempts, 1, 100000000);
  internal::CheckIntRange(where, "transient", transient, 0, INT64_MAX / 4);
  internal::CheckIntRange(where, "record", record, 1, 100000000);
  const int64_t total = int64_t{num_values} * attempts * record;
  if (total > kMaxSamples) {
    internal::Fail(where, "num_values*attempts*record", fmt::format("{}", total),
                   fmt::format("<= {}", kMaxSamples));
  }
  internal::CheckFinite(where, "x0_lo", x0_lo);
  internal::CheckFinite(where, "x0_hi", x0_hi);
  if (!(x0_lo <= x0_hi)) {
    internal::Fail(where, "x0_hi", fmt::format("{}", x0_hi), fmt::format(">= x0_lo = {}", x0_lo));
  }
  period.Validate(fmt::format("{}.period", where));
  // Every value must give a valid network (checked before any parallel work).
  for (int k = 0; k < num_values; ++k) {
    NetworkSpec n = base;
    SetParameter(n, parameter, ValueAt(*this, k));
    n.Validate(fmt::format("{}.base[{} = {}]", where, ToString(parameter), ValueAt(*this, k)));
    internal::CheckIntRange(where, "device", device, 0, n.num_devices - 1);
  }
}

BifurcationResult ComputeBifurcation(const BifurcationSpec& spec) {
  spec.Validate();
  BifurcationResult r;
  const size_t items = static_cast<size_t>(spec.num_values) * static_cast<size_t>(spec.attempts);
  r.attempts = spec.attempts;
  r.record = spec.record;
  for (int k = 0; k < spec.num_values; ++k) r.values.push_back(ValueAt(spec, k));
  r.samples.assign(items * static_cast<size_t>(spec.record), 0.0);
  r.outcome.assign(items, RunOutcome{});

  // Fixed partition into blocks (independent of threads): contiguous items of equal m.
  std::vector<Block> blocks;
  std::vector<char> batched;
  const bool m_varies = spec.parameter == SweepParameter::kM;
  for (size_t i = 0; i < items;) {
    const int k = static_cast<int>(i / static_cast<size_t>(spec.attempts));
    NetworkSpec n = spec.base;
    SetParameter(n, spec.parameter, ValueAt(spec, k));
    const bool fast = Batchable(n);
    size_t end = i + (fast ? kLanes : 1);
    if (m_varies) end = std::min(end, static_cast<size_t>(k + 1) * static_cast<size_t>(spec.attempts));
    end = std::min(end, items);
    blocks.push_back({i, static_cast<int>(end - i)});
    batched.push_back(fast ? 1 : 0);
    i = end;
  }

  const long nb = static_cast<long>(blocks.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long bi = 0; bi < nb; ++bi) {
    const Block& b = blocks[static_cast<size_t>(bi)];
    if (batched[static_cast<size_t>(bi)]) {
      RunBatched(spec, b, r);
    } else {
      for (int l = 0; l < b.count; ++l) RunGeneric(spec, b.first + static_cast<size_t>(l), r);
    }
  }

  if (spec.classify) {
    r.orbit.resize(items);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < static_cast<long>(items); ++i) {
      const size_t it = static_cast<size_t>(i);
      if (!r.outcome[it].ok()) {
        r.orbit[it].kind = OrbitKind::kDiverged;
        r.orbit[it].outcome = r.outcome[it];
        continue;
      }
      r.orbit[it] = ClassifySeries(
          std::span<const double>(r.samples.data() + it * static_cast<size_t>(spec.record),
                                  static_cast<size_t>(spec.record)),
          spec.period);
    }
  }
  return r;
}

}  // namespace shoal::osc
