#include "oscillators/bifurcation.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "common/random.h"
#include "oscillators/internal/lane_kernel.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

namespace {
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

// Lanes per block: long inner loops (up to 128 lanes) while the block's five m x lanes arrays
// stay within ~256 KB (L2); at least 16 lanes.
int LanesFor(int m) { return std::clamp(6400 / m, 16, 128); }

void RunBatched(const BifurcationSpec& s, const Block& b, BifurcationResult& r) {
  internal::Lanes L;
  L.used = b.count;
  L.n = (b.count + internal::kLaneMultiple - 1) / internal::kLaneMultiple *
        internal::kLaneMultiple;  // zero padding
  bool self = true, delay = false, coupled = false;
  for (int l = 0; l < b.count; ++l) {
    const size_t item = b.first + static_cast<size_t>(l);
    const int k = static_cast<int>(item / static_cast<size_t>(s.attempts));
    const int a = static_cast<int>(item % static_cast<size_t>(s.attempts));
    const NetworkModel model(ItemSpec(s, k, a));
    const int m = model.num_devices();
    if (l == 0) {
      L.m = m;
      const size_t size = static_cast<size_t>(m) * static_cast<size_t>(L.n);
      for (auto* v : {&L.alpha, &L.g, &L.x, &L.p1, &L.p2}) v->assign(size, 0.0);
      for (auto* v : {&L.k3, &L.k4}) v->assign(static_cast<size_t>(L.n), 0.0);
      L.diverged.assign(static_cast<size_t>(b.count), -1);
      self = m == 1 || model.spec().include_self;
    }
    const std::vector<double> g = BatchGains(model);
    const Eigen::VectorXd x0 = ItemInitial(s, k, a, m);
    for (int j = 0; j < m; ++j) {
      const size_t q = static_cast<size_t>(j) * static_cast<size_t>(L.n) + static_cast<size_t>(l);
      L.alpha[q] = model.alpha(j);
      L.g[q] = g[static_cast<size_t>(j)];
      coupled = coupled || L.g[q] != 0.0;
      L.x[q] = L.p1[q] = L.p2[q] = x0[j];  // history x_{-1} = x_{-2} = x_0
    }
    L.k3[static_cast<size_t>(l)] = model.spec().k3;
    L.k4[static_cast<size_t>(l)] = model.spec().k4;
    delay = delay || model.spec().k3 != 0.0 || model.spec().k4 != 0.0;
  }
  internal::LaneRecord rec;
  rec.transient = s.transient;
  rec.record = s.record;
  rec.device = s.device;
  rec.threshold = s.base.divergence_threshold;
  rec.out = r.samples.data() + b.first * static_cast<size_t>(s.record);
  internal::RunLanes(s.base.map, self, delay, coupled, L, rec);
  for (int l = 0; l < b.count; ++l) {
    const int64_t d = L.diverged[static_cast<size_t>(l)];
    if (d < 0) continue;
    r.outcome[b.first + static_cast<size_t>(l)] = {RunStatus::kDiverged, d};
    for (int q = 0; q < s.record; ++q) rec.out[static_cast<size_t>(l) * s.record + q] = 0.0;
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
    if (!n.IsValid()) {  // format the location only on failure (this loop runs per value)
      n.Validate(fmt::format("{}.base[{} = {}]", where, ToString(parameter), ValueAt(*this, k)));
    }
    if (device < 0 || device >= n.num_devices) {
      internal::CheckIntRange(where, "device", device, 0, n.num_devices - 1);
    }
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
    size_t end = i + static_cast<size_t>(fast ? LanesFor(n.num_devices) : 1);
    if (m_varies) end = std::min(end, static_cast<size_t>(k + 1) * static_cast<size_t>(spec.attempts));
    end = std::min(end, items);
    blocks.push_back({i, static_cast<int>(end - i)});
    batched.push_back(fast ? 1 : 0);
    i = end;
  }

  const long nb = static_cast<long>(blocks.size());
  // Static round-robin over the fixed blocks: block costs grow with m in an m sweep, so
  // interleaving balances the threads; the partition itself never depends on the schedule.
#pragma omp parallel for schedule(static, 1)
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
