#include "field/field_solver.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "field/cholmod_solver.h"
#include "field/internal/lattice_green.h"
#include "field/scattering_source.h"
#include "field/tank_calibration.h"
#include "field/tank_green.h"

namespace shoal::field {

namespace {

constexpr double kMinWaterConductivity = 0.005;  // [S/m] fresh water (DESIGN.md)
constexpr double kMaxWaterConductivity = 5.0;    // [S/m] sea water

double HalfPhysicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? 0.5 * static_cast<double>(pages) * page : 4e9;
}

std::string Where(const Eigen::Vector3d& p) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g}) m", p.x(), p.y(), p.z());
}

}  // namespace

double EstimateGridMemoryBytes(const Grid& grid, int num_rhs) {
  // Per cell: the map (3 faces, sigma, fractions, state: 37 B) twice (previous map for the
  // change list), the solver's copy of the conductances (33 B), the CSC matrix (4 entries
  // of value + index + column pointer: 72 B), labelling (8 B), fields (phi, E, J: 56 B)
  // and 4 vectors per right-hand side (32 B each).
  constexpr double kPerCell = 2 * 37 + 33 + 72 + 8 + 56;
  return static_cast<double>(grid.num_cells()) * (kPerCell + 32.0 * std::max(1, num_rhs));
}

struct FieldSolver::Impl {
  FieldSpec spec;
  std::vector<Shape> shapes;
  ConductivityMap map;
  bool has_map = false;
  std::unique_ptr<LinearSolver> solver;
  SolverStats empty_stats;
  std::optional<TankCalibration> calibration;  // when spec.calibration is kHomogeneousTank
  // The emitters' potentials of the last SolveTransfer: iterative solvers start from them
  // (a warm start; direct solvers leave it empty). kSplit: the scattered fields phi_r.
  Eigen::MatrixXd transfer_fields;
  // kSplit: the water-only tank's Green's function and the faces carrying the bodies' source
  // (recomputed after each Update).
  std::optional<TankGreen> green;
  BodyFaces body_faces;
  bool body_faces_valid = false;
  // kSplit: what PredictTransfer reuses. The last solve's electrode positions (E+, E- per
  // emitter, then R+, R- per receiver), shapes and scattered parts; the solve before it (same
  // layout) and the motion between the two.
  struct Solved {
    std::vector<Eigen::Vector3d> electrodes;
    std::vector<Shape> shapes;
    Eigen::MatrixXd R_scattered;
    Eigen::VectorXd self_scattered;
  };
  std::optional<Solved> last, previous;
  double previous_motion = 0;  // [m] between `previous` and `last`

  int n() const { return static_cast<int>(spec.grid.num_cells()); }

  void RequireMap() const {
    if (!has_map) throw InputError("FieldSolver: call Update(shapes) before solving");
  }
};

FieldSolver::FieldSolver(const FieldSpec& spec) : impl_(std::make_unique<Impl>()) {
  const Grid& g = spec.grid;
  const double s = spec.water_conductivity;
  if (!(s >= kMinWaterConductivity && s <= kMaxWaterConductivity)) {
    throw InputError(spec.where, fmt::format("water conductivity = {} S/m; must be in [{}, {}]"
                                             " (fresh to sea water)",
                                             s, kMinWaterConductivity, kMaxWaterConductivity));
  }
  if (g.nx < 1 || g.ny < 1 || g.nz < 1 || !(g.h > 0) || !std::isfinite(g.h) ||
      (g.is_2d() && g.nz != 1) || g.num_cells() > std::numeric_limits<int>::max() ||
      g.num_cells() < 2) {
    throw InputError(spec.where, fmt::format("grid {} x {} x {} with h = {} m is not a valid grid"
                                             " (build it with MakeTankGrid; >= 2 cells)",
                                             g.nx, g.ny, g.nz, g.h));
  }
  try {
    spec.raster.Validate();
  } catch (const InputError& e) {
    throw InputError(spec.where, e.what());
  }
  if (!(spec.memory_limit_bytes >= 0)) {
    throw InputError(spec.where,
                     fmt::format("memory_limit_bytes = {}; must be >= 0", spec.memory_limit_bytes));
  }
  const double limit = spec.memory_limit_bytes > 0 ? spec.memory_limit_bytes : HalfPhysicalMemory();
  const double need = EstimateGridMemoryBytes(g, 1);
  if (need > limit) {
    throw InputError(
        spec.where,
        fmt::format(
            "grid {} x {} x {} = {} cells needs about {:.3g} GB for the conductivity map, operator"
            " and vectors (before any factor), more than the memory limit of {:.3g} GB; use a"
            " larger cell size",
            g.nx, g.ny, g.nz, g.num_cells(), need / 1e9, limit / 1e9));
  }
  impl_->spec = spec;
  if (spec.method == TransferMethod::kSplit) {
    impl_->green.emplace(g.size(), s, g.is_2d() ? g.sheet_depth : 0.0);
  }
  if (spec.method == TransferMethod::kGrid &&
      spec.calibration == TransferCalibration::kHomogeneousTank) {
    impl_->calibration.emplace(g, s);
  }
  if (!impl_->spec.solver_factory) impl_->spec.solver_factory = MakeCholmodFactory();
  impl_->empty_stats.name = "none";
}

FieldSolver::~FieldSolver() = default;
FieldSolver::FieldSolver(FieldSolver&&) noexcept = default;
FieldSolver& FieldSolver::operator=(FieldSolver&&) noexcept = default;

int FieldSolver::Update(const std::vector<Shape>& shapes) {
  Impl& m = *impl_;
  for (const Shape& s : shapes) ValidateShape(s);
  ConductivityMap next =
      RasteriseConductivity(m.spec.grid, m.spec.water_conductivity, shapes, m.spec.raster);
  int changed;
  if (!m.solver) {
    m.solver = m.spec.solver_factory(next.system);
    SHOAL_CHECK(m.solver != nullptr) << "the solver factory returned no solver";
    m.solver->Setup(next.system);
    changed = m.n();
  } else {
    const std::vector<int> cells = ChangedCells(m.map.system, next.system);
    changed = static_cast<int>(cells.size());
    if (!cells.empty()) m.solver->Update(next.system, cells);
  }
  m.map = std::move(next);
  m.has_map = true;
  m.shapes = shapes;
  if (changed > 0) m.body_faces_valid = false;
  return changed;
}

CellStencil FieldSolver::Stencil(const Electrode& e) const {
  const Impl& m = *impl_;
  m.RequireMap();
  ValidateElectrode(e);
  const Grid& g = m.spec.grid;
  if (!g.Contains_W(e.p_W)) {
    const Eigen::Vector3d hi = g.origin_W + g.size();
    throw InputError(e.where, fmt::format("electrode '{}' at {} is outside the water of the tank"
                                          " [{}, {}]",
                                          e.name, Where(e.p_W), Where(g.origin_W), Where(hi)));
  }
  const double cap = m.spec.raster.max_conductivity_contrast;
  for (const Shape& s : m.shapes) {
    const bool insulator = s.conductivity < m.spec.water_conductivity / cap;
    if (insulator &&
        SignedDistance(s, g.is_2d() ? Eigen::Vector3d(e.p_W.x(), e.p_W.y(),
                                                      g.origin_W.z() + 0.5 * g.sheet_depth)
                                    : e.p_W) < 0) {
      throw InputError(e.where, fmt::format("electrode '{}' at {} is inside the insulator '{}';"
                                            " electrodes must touch water",
                                            e.name, Where(e.p_W), s.name));
    }
  }
  // Trilinear weights on the surrounding cell centres, clamped at the walls.
  const int dims[3] = {g.nx, g.ny, g.nz};
  int i0[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    if (a == 2 && g.is_2d()) {
      i0[a] = 0;
      t[a] = 0;
      continue;
    }
    const double u = std::clamp((e.p_W[a] - g.origin_W[a]) / g.h - 0.5, 0.0, dims[a] - 1.0);
    i0[a] = std::min(static_cast<int>(std::floor(u)), std::max(0, dims[a] - 2));
    t[a] = u - i0[a];
  }
  CellStencil st;
  double total = 0;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double w = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
        if (w <= 0) continue;
        const int c = g.CellIndex(i0[0] + dx, i0[1] + dy, i0[2] + dz);
        if (m.map.cell_state[c] == CellState::kSealedPocket) {
          throw InputError(
              e.where,
              fmt::format("electrode '{}' at {} is in a water pocket sealed off from the rest of "
                          "the tank by"
                          " insulators; no current can flow between it and the other electrodes",
                          e.name, Where(e.p_W)));
        }
        if (!m.map.system.active[c]) continue;
        st.terms.emplace_back(c, w);
        total += w;
      }
  if (total < 1e-9) {
    throw InputError(e.where, fmt::format("electrode '{}' at {} has no water cell around it (it"
                                          " is inside an insulator at this resolution)",
                                          e.name, Where(e.p_W)));
  }
  for (auto& term : st.terms) term.second /= total;
  return st;
}

double FieldSolver::SubgridSelfCorrection(const Electrode& e) const {
  const Impl& m = *impl_;
  const CellStencil st = Stencil(e);
  const Grid& g = m.spec.grid;
  // Conductivity around the electrode: the non-insulating part of its cells.
  double sigma = 0;
  for (auto [c, w] : st.terms) {
    sigma += w * m.map.cell_sigma[c] / std::max(1e-12, 1.0 - m.map.insulator_fraction[c]);
  }
  double discrete = 0;  // sum_ij w_i w_j G(c_i - c_j) (3D) or D2 (2D)
  for (auto [ci, wi] : st.terms) {
    const auto a = g.CellIjk(ci);
    for (auto [cj, wj] : st.terms) {
      const auto b = g.CellIjk(cj);
      discrete += wi * wj *
                  (g.is_2d() ? internal::LatticeGreenDifference2(a[0] - b[0], a[1] - b[1])
                             : internal::LatticeGreen3(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    }
  }
  constexpr double kPi = std::numbers::pi;
  if (g.is_2d()) {
    const double d = g.sheet_depth;
    return (std::log(g.h / e.radius) - internal::kLattice2Offset) / (2 * kPi * sigma * d) +
           discrete / (sigma * d);
  }
  return 1.0 / (4 * kPi * sigma * e.radius) - discrete / (sigma * g.h);
}

Eigen::MatrixXd FieldSolver::SolveCellCurrents(const Eigen::MatrixXd& q) {
  Impl& m = *impl_;
  m.RequireMap();
  SHOAL_CHECK(q.rows() == m.n()) << q.rows() << " rows for " << m.n() << " cells";
  Eigen::MatrixXd b = q;
  for (int c = 0; c < m.n(); ++c) {
    if (!m.map.system.active[c]) b.row(c).setZero();
  }
  Eigen::MatrixXd x;
  m.solver->Solve(b, &x);
  if (!x.allFinite()) throw NumericalError("field solve returned non-finite potentials");
  return x;
}

namespace {
void AddStencil(const CellStencil& st, double scale, double* column) {
  for (auto [c, w] : st.terms) column[c] += scale * w;
}
// The pair's vector: +w on the plus stencil, -w on the minus one (the same terms, in the
// same order, that AddStencil(plus, 1) and AddStencil(minus, -1) inject).
SparseCells PairVector(const CellStencil& plus, const CellStencil& minus) {
  SparseCells v;
  v.reserve(plus.terms.size() + minus.terms.size());
  for (auto [c, w] : plus.terms) v.emplace_back(c, w);
  for (auto [c, w] : minus.terms) v.emplace_back(c, -w);
  return v;
}
void CheckPair(const ElectrodePair& p, const CellStencil& a, const CellStencil& b) {
  if (a.terms == b.terms) {
    throw InputError(p.plus.where, fmt::format("electrode pair '{}': '{}' and '{}' sit at the same"
                                               " grid position; separate them by a cell or more",
                                               p.name, p.plus.name, p.minus.name));
  }
}
}  // namespace

TransferResult FieldSolver::SolveTransfer(const std::vector<ElectrodePair>& emitters,
                                          const std::vector<ElectrodePair>& receivers) {
  Impl& m = *impl_;
  m.RequireMap();
  const int ne = static_cast<int>(emitters.size());
  const int nr = static_cast<int>(receivers.size());
  std::vector<CellStencil> ep(ne), em(ne), rp(nr), rm(nr);
  for (int e = 0; e < ne; ++e) {
    ep[e] = Stencil(emitters[e].plus);
    em[e] = Stencil(emitters[e].minus);
    CheckPair(emitters[e], ep[e], em[e]);
  }
  for (int r = 0; r < nr; ++r) {
    rp[r] = Stencil(receivers[r].plus);
    rm[r] = Stencil(receivers[r].minus);
  }
  if (m.spec.method == TransferMethod::kSplit) return SolveTransferSplit(emitters, receivers, ep, em, rp, rm);
  TransferResult out;
  out.R.setZero(nr, ne);
  out.self_R.setZero(ne);
  out.self_R_grid.setZero(ne);
  if (ne > 0) {
    // Sources: 1 A into E+ and out of E-. Readings: phi(R+) - phi(R-) of every receiver
    // pair, then each emitter's own pair (its grid self-resistance). Dropped cells are not in
    // the stencils; the solver reads bilinear forms of A^{-1} (CHOLMOD without full fields).
    std::vector<SparseCells> sources(ne), readings(nr + ne);
    for (int e = 0; e < ne; ++e) sources[e] = PairVector(ep[e], em[e]);
    for (int r = 0; r < nr; ++r) readings[r] = PairVector(rp[r], rm[r]);
    for (int e = 0; e < ne; ++e) readings[nr + e] = sources[e];
    const Eigen::MatrixXd v =
        m.solver->SolveBilinear(m.n(), sources, readings, &m.transfer_fields);
    if (!v.allFinite()) throw NumericalError("field solve returned non-finite readings");
    out.R = v.topRows(nr);
    for (int e = 0; e < ne; ++e) {
      out.self_R_grid[e] = v(nr + e, e);
      const Electrode& a = emitters[e].plus;
      const Electrode& b = emitters[e].minus;
      out.self_R[e] = out.self_R_grid[e] + SubgridSelfCorrection(a) + SubgridSelfCorrection(b) +
                      a.contact_resistance + b.contact_resistance;
    }
    if (m.calibration) {
      std::vector<CalibrationPair> ce(ne), cr(nr);
      for (int e = 0; e < ne; ++e) {
        ce[e] = {{emitters[e].plus.p_W, ep[e].terms}, {emitters[e].minus.p_W, em[e].terms}};
      }
      for (int r = 0; r < nr; ++r) {
        cr[r] = {{receivers[r].plus.p_W, rp[r].terms}, {receivers[r].minus.p_W, rm[r].terms}};
      }
      out.R += m.calibration->Correction(ce, cr);
      out.self_R += m.calibration->SelfCorrection(ce);  // self_R_grid stays the grid value
    }
  }
  out.R_scattered = out.R;
  out.stats = m.solver->stats();
  return out;
}

namespace {
// Coinciding electrodes (a pair that both drives and is read): closer than this [m].
constexpr double kCoincident = 1e-9;

std::vector<Eigen::Vector3d> ElectrodePositions(const std::vector<ElectrodePair>& emitters,
                                                const std::vector<ElectrodePair>& receivers) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& e : emitters) {
    p.push_back(e.plus.p_W);
    p.push_back(e.minus.p_W);
  }
  for (const auto& r : receivers) {
    p.push_back(r.plus.p_W);
    p.push_back(r.minus.p_W);
  }
  return p;
}

// Largest displacement [m] of an electrode or a shape point between two states (shapes
// matched by index; a rotation counts as angle x the shape's bounding half-diagonal).
double Motion(const std::vector<Eigen::Vector3d>& a,
              const std::vector<Shape>& sa,
              const std::vector<Eigen::Vector3d>& b,
              const std::vector<Shape>& sb) {
  double m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  for (size_t i = 0; i < sa.size() && i < sb.size(); ++i) {
    const auto [lo, hi] = BoundingBox_W(sa[i]);
    const double reach = 0.5 * (hi - lo).norm();
    const Eigen::Matrix3d dr = sa[i].R_WB.transpose() * sb[i].R_WB;
    const double angle = std::acos(std::clamp(0.5 * (dr.trace() - 1), -1.0, 1.0));
    m = std::max(m, (sa[i].p_W - sb[i].p_W).norm() + angle * reach);
  }
  return m;
}
}  // namespace

void FieldSolver::WaterTransfer(const std::vector<ElectrodePair>& emitters,
                                const std::vector<ElectrodePair>& receivers,
                                Eigen::MatrixXd* R,
                                Eigen::VectorXd* self) const {
  const Impl& m = *impl_;
  const Grid& g = m.spec.grid;
  const TankGreen& green = *m.green;
  const int ne = static_cast<int>(emitters.size());
  const int nr = static_cast<int>(receivers.size());
  auto rel = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d r = p - g.origin_W;
    if (g.is_2d()) r.z() = 0;
    return r;
  };
  // Each emitter electrode as a prepared source of the water-only tank.
  std::vector<TankGreen::Source> src(2 * ne);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < 2 * ne; ++i) {
    const Electrode& e = i % 2 == 0 ? emitters[i / 2].plus : emitters[i / 2].minus;
    src[i] = green.Prepare(rel(e.p_W));
  }
  // Electrode self term: the free-space singularity at the electrode's radius (a small sphere,
  // 2D a line electrode through the sheet) plus the tank's regular part there.
  const double sigma = m.spec.water_conductivity;
  constexpr double kPi = std::numbers::pi;
  auto self_term = [&](const Electrode& e, const TankGreen::Source& s) {
    const double singular = g.is_2d() ? -std::log(e.radius) / (2 * kPi * sigma * g.sheet_depth)
                                      : 1 / (4 * kPi * sigma * e.radius);
    return singular + green.RegularPart(s, e.radius);
  };
  // G(x, source) with the self term for an electrode at the source itself.
  auto coupling = [&](const Electrode& x, const TankGreen::Source& s, const Electrode& se) {
    if ((x.p_W - se.p_W).norm() < kCoincident) return self_term(se, s);
    return green.Green(rel(x.p_W), s);
  };
  R->resize(nr, ne);
#pragma omp parallel for schedule(static) collapse(2)
  for (int r = 0; r < nr; ++r)
    for (int e = 0; e < ne; ++e) {
      const ElectrodePair& a = receivers[r];
      const ElectrodePair& b = emitters[e];
      (*R)(r, e) = coupling(a.plus, src[2 * e], b.plus) - coupling(a.plus, src[2 * e + 1], b.minus) -
                   coupling(a.minus, src[2 * e], b.plus) + coupling(a.minus, src[2 * e + 1], b.minus);
    }
  self->resize(ne);
  for (int e = 0; e < ne; ++e) {
    const Electrode& a = emitters[e].plus;
    const Electrode& b = emitters[e].minus;
    (*self)[e] = self_term(a, src[2 * e]) + self_term(b, src[2 * e + 1]) -
                 2 * green.Green(rel(a.p_W), src[2 * e + 1]) + a.contact_resistance +
                 b.contact_resistance;
  }
}

TransferPrediction FieldSolver::PredictTransfer(const std::vector<ElectrodePair>& emitters,
                                                const std::vector<ElectrodePair>& receivers,
                                                const std::vector<Shape>& shapes) const {
  const Impl& m = *impl_;
  if (m.spec.method != TransferMethod::kSplit) {
    throw InputError("PredictTransfer: needs TransferMethod::kSplit");
  }
  const int ne = static_cast<int>(emitters.size()), nr = static_cast<int>(receivers.size());
  if (!m.last || m.last->R_scattered.rows() != nr || m.last->R_scattered.cols() != ne ||
      m.last->shapes.size() != shapes.size()) {
    throw InputError(fmt::format(
        "PredictTransfer: {} emitters, {} receivers and {} shapes do not match the last"
        " SolveTransfer; solve first",
        ne, nr, shapes.size()));
  }
  for (const auto& p : emitters) {
    ValidateElectrode(p.plus);
    ValidateElectrode(p.minus);
  }
  for (const auto& p : receivers) {
    ValidateElectrode(p.plus);
    ValidateElectrode(p.minus);
  }
  TransferPrediction out;
  WaterTransfer(emitters, receivers, &out.R, &out.self_R);
  out.R += m.last->R_scattered;
  out.self_R += m.last->self_scattered;
  out.motion = Motion(ElectrodePositions(emitters, receivers), shapes, m.last->electrodes,
                      m.last->shapes);
  if (m.previous && m.previous_motion > 0) {
    const double scale = out.motion / m.previous_motion;
    out.R_error = (m.last->R_scattered - m.previous->R_scattered).cwiseAbs() * scale;
    out.self_R_error = (m.last->self_scattered - m.previous->self_scattered).cwiseAbs() * scale;
  } else {
    const double scale = out.motion / m.spec.grid.h;
    out.R_error = m.last->R_scattered.cwiseAbs() * scale;
    out.self_R_error = m.last->self_scattered.cwiseAbs() * scale;
  }
  return out;
}

TransferResult FieldSolver::SolveTransferSplit(const std::vector<ElectrodePair>& emitters,
                                               const std::vector<ElectrodePair>& receivers,
                                               const std::vector<CellStencil>& ep,
                                               const std::vector<CellStencil>& em,
                                               const std::vector<CellStencil>& rp,
                                               const std::vector<CellStencil>& rm) {
  Impl& m = *impl_;
  const Grid& g = m.spec.grid;
  const TankGreen& green = *m.green;
  const int ne = static_cast<int>(emitters.size());
  const int nr = static_cast<int>(receivers.size());
  TransferResult out;
  out.R.setZero(nr, ne);
  out.R_scattered.setZero(nr, ne);
  out.self_R.setZero(ne);
  out.self_R_grid.setZero(ne);
  if (ne == 0) {
    out.stats = m.solver->stats();
    return out;
  }
  auto rel = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d r = p - g.origin_W;
    if (g.is_2d()) r.z() = 0;
    return r;
  };
  std::vector<TankGreen::Source> src(2 * ne);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < 2 * ne; ++i) {
    const Electrode& e = i % 2 == 0 ? emitters[i / 2].plus : emitters[i / 2].minus;
    src[i] = green.Prepare(rel(e.p_W));
  }
  // The bodies' scattering sources.
  if (!m.body_faces_valid) {
    const double gw = m.spec.water_conductivity * (g.is_2d() ? g.sheet_depth : g.h);
    m.body_faces = FindBodyFaces(g, m.map.system, gw);
    m.body_faces_valid = true;
  }
  std::vector<SparseCells> sources(ne), readings(nr + ne);
  for (int e = 0; e < ne; ++e) {
    sources[e] = ScatteringSource(green, g, m.body_faces, {&src[2 * e], &src[2 * e + 1]},
                                  {1.0, -1.0}, g.h);
  }
  for (int r = 0; r < nr; ++r) readings[r] = PairVector(rp[r], rm[r]);
  for (int e = 0; e < ne; ++e) readings[nr + e] = PairVector(ep[e], em[e]);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(nr + ne, ne);
  if (!m.body_faces.empty()) {
    v = m.solver->SolveBilinear(m.n(), sources, readings, &m.transfer_fields);
    if (!v.allFinite()) throw NumericalError("field solve returned non-finite readings");
  }
  // R = exact water-only transfer + scattered reading.
  Eigen::MatrixXd water;
  Eigen::VectorXd water_self;
  WaterTransfer(emitters, receivers, &water, &water_self);
  out.R_scattered = v.topRows(nr);
  out.R = water + out.R_scattered;
  for (int e = 0; e < ne; ++e) out.self_R_grid[e] = v(nr + e, e);
  out.self_R = water_self + out.self_R_grid;
  // Keep what PredictTransfer needs; the solve before this one stays as history if the layout
  // (emitter, receiver and shape counts) is unchanged.
  Impl::Solved now{ElectrodePositions(emitters, receivers), m.shapes, out.R_scattered,
                   out.self_R_grid};
  if (m.last && m.last->R_scattered.rows() == nr && m.last->R_scattered.cols() == ne &&
      m.last->shapes.size() == m.shapes.size()) {
    const double motion = Motion(now.electrodes, now.shapes, m.last->electrodes, m.last->shapes);
    if (motion > 0) {
      m.previous = std::move(m.last);
      m.previous_motion = motion;
    }
  } else {
    m.previous.reset();
    m.previous_motion = 0;
  }
  m.last = std::move(now);
  out.stats = m.solver->stats();
  return out;
}

CellFields FieldSolver::ComputeFields(const std::vector<ElectrodePair>& emitters,
                                      const Eigen::VectorXd& currents) {
  Impl& m = *impl_;
  m.RequireMap();
  if (currents.size() != static_cast<long>(emitters.size())) {
    throw InputError(fmt::format("ComputeFields: {} currents for {} emitters", currents.size(),
                                 emitters.size()));
  }
  if (!currents.allFinite()) throw InputError("ComputeFields: currents must be finite");
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(m.n(), 1);
  for (size_t e = 0; e < emitters.size(); ++e) {
    const CellStencil a = Stencil(emitters[e].plus), b = Stencil(emitters[e].minus);
    CheckPair(emitters[e], a, b);
    AddStencil(a, currents[e], q.data());
    AddStencil(b, -currents[e], q.data());
  }
  return FieldsFromPotential(SolveCellCurrents(q).col(0));
}

CellFields FieldSolver::FieldsFromPotential(const Eigen::VectorXd& phi) const {
  const Impl& m = *impl_;
  m.RequireMap();
  const Grid& g = m.spec.grid;
  const FaceSystem& s = m.map.system;
  SHOAL_CHECK(phi.size() == m.n()) << phi.size();
  CellFields f;
  f.phi = phi;
  f.E.setZero(3, m.n());
  f.J.setZero(3, m.n());
  const double area = g.is_2d() ? g.h * g.sheet_depth : g.h * g.h;
  const int axes = g.is_2d() ? 2 : 3;
  const int stride[3] = {1, g.nx, g.nx * g.ny};
#pragma omp parallel for schedule(static)
  for (int c = 0; c < m.n(); ++c) {
    if (!s.active[c]) continue;
    const auto ijk = g.CellIjk(c);
    for (int a = 0; a < axes; ++a) {
      const int dim = a == 0 ? g.nx : a == 1 ? g.ny : g.nz;
      double e_sum = 0, j_sum = 0;
      int open = 0;
      for (int side = 0; side < 2; ++side) {
        int fi[3] = {ijk[0], ijk[1], ijk[2]};
        if (side == 1) fi[a] += 1;
        const double gf = a == 0   ? s.gx[s.XFace(fi[0], fi[1], fi[2])]
                          : a == 1 ? s.gy[s.YFace(fi[0], fi[1], fi[2])]
                                   : s.gz[s.ZFace(fi[0], fi[1], fi[2])];
        const int nb_index = ijk[a] + (side == 1 ? 1 : -1);
        if (!(gf > 0) || nb_index < 0 || nb_index >= dim) continue;
        const int nb = c + (side == 1 ? stride[a] : -stride[a]);
        // Difference in the +a direction across this face.
        const double dphi = side == 1 ? phi[nb] - phi[c] : phi[c] - phi[nb];
        e_sum += -dphi / g.h;
        j_sum += -gf * dphi / area;
        ++open;
      }
      f.E(a, c) = open > 0 ? e_sum / open : 0.0;
      f.J(a, c) = 0.5 * j_sum;
    }
  }
  return f;
}

const FieldSpec& FieldSolver::model() const { return impl_->spec; }

const ConductivityMap& FieldSolver::map() const {
  impl_->RequireMap();
  return impl_->map;
}

const SolverStats& FieldSolver::solver_stats() const {
  return impl_->solver ? impl_->solver->stats() : impl_->empty_stats;
}

}  // namespace shoal::field
