// Transfer resistances as bilinear readings of A^{-1} (LinearSolver::SolveBilinear): the
// default implementation (full solves, used by PFMG) against a dense inverse, and
// FieldSolver::SolveTransfer against the full-potential path (SolveCellCurrents, then the
// trilinear readings), with CHOLMOD (sparse forward solves, up/downdates in 2D) and PFMG.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "field/cholmod_solver.h"
#include "field/field_solver.h"
#include "field/pfmg_solver.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/dense_operator.h"

namespace shoal::field {
namespace {

using testing::Pair;

// ---- Default SolveBilinear (PFMG) against a dense inverse ---------------------------------

// Uniform water (1 S faces) with an insulating block of cells (dropped), ground at cell 0.
FaceSystem TankWithHole(int nx, int ny, int nz) {
  FaceSystem s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  s.active.assign(s.num_cells(), 1);
  s.gx.assign(static_cast<size_t>(nx + 1) * ny * nz, 0.0);
  s.gy.assign(static_cast<size_t>(nx) * (ny + 1) * nz, 0.0);
  s.gz.assign(nz > 1 ? static_cast<size_t>(nx) * ny * (nz + 1) : 0, 0.0);
  auto hole = [&](int i, int j, int k) {
    return i >= nx / 3 && i < nx / 3 + 3 && j >= ny / 3 && j < ny / 3 + 2 && k <= nz / 2;
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (hole(i, j, k)) {
          s.active[s.CellIndex(i, j, k)] = 0;
          continue;
        }
        const double g = 1.0 + 0.5 * ((i + 2 * j + 3 * k) % 3);  // [S] mildly varying
        if (i > 0 && !hole(i - 1, j, k)) s.gx[s.XFace(i, j, k)] = g;
        if (j > 0 && !hole(i, j - 1, k)) s.gy[s.YFace(i, j, k)] = g;
        if (k > 0 && !hole(i, j, k - 1)) s.gz[s.ZFace(i, j, k)] = g;
      }
  s.ground_cell = 0;
  s.ground_conductance = 1.0;
  return s;
}

using testing::DenseOperator;

// Electrode-pair-like vectors: +w on two cells, -w on two others; one term on an inactive
// cell (ignored by the solvers, zeroed in the reference).
std::vector<SparseCells> PairVectors(const FaceSystem& s, int count) {
  std::vector<SparseCells> v;
  const int n = s.num_cells();
  for (int k = 0; k < count; ++k) {
    const int a = (7 + 13 * k) % n, b = (a + 1) % n, c = (n - 5 - 11 * k) % n, d = (c + s.nx) % n;
    v.push_back({{a, 0.7}, {b, 0.3}, {c, -0.6}, {d, -0.4}});
  }
  for (int c = 0; c < n; ++c) {
    if (!s.active[c]) {
      v.front().emplace_back(c, 0.25);
      break;
    }
  }
  return v;
}

Eigen::MatrixXd DenseBilinear(const FaceSystem& s,
                              const std::vector<SparseCells>& sources,
                              const std::vector<SparseCells>& readings) {
  auto dense = [&](const std::vector<SparseCells>& vs) {
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(s.num_cells(), static_cast<int>(vs.size()));
    for (size_t k = 0; k < vs.size(); ++k)
      for (auto [c, x] : vs[k])
        if (s.active[c]) w(c, static_cast<int>(k)) += x;
    return w;
  };
  return dense(readings).transpose() * DenseOperator(s).ldlt().solve(dense(sources));
}

double MaxRelative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) {
  return (a - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

// PCG stops at relative residual 1e-10 (PfmgOptions default); the potential error is at most
// cond(A) (~1e3 on these grids) times that, so readings agree to 1e-7 of the largest.
constexpr double kPfmgTol = 1e-7;

TEST(DefaultSolveBilinear, PfmgReadingsMatchADenseInverseIn2DAnd3D) {
  for (int nz : {1, 6}) {
    const FaceSystem s = TankWithHole(12, 10, nz);
    PfmgSolver solver;
    solver.Setup(s);
    const std::vector<SparseCells> sources = PairVectors(s, 3);
    const std::vector<SparseCells> readings = PairVectors(s, 5);
    const Eigen::MatrixXd out = solver.SolveBilinear(s.num_cells(), sources, readings, nullptr);
    EXPECT_LT(MaxRelative(out, DenseBilinear(s, sources, readings)), kPfmgTol) << "nz = " << nz;
    EXPECT_EQ(solver.stats().solves, 3);  // one full solve per source
  }
}

TEST(DefaultSolveBilinear, KeepsThePotentialsInFieldsAsTheNextWarmStart) {
  const FaceSystem s = TankWithHole(16, 12, 1);
  PfmgSolver solver;
  solver.Setup(s);
  const std::vector<SparseCells> v = PairVectors(s, 2);
  Eigen::MatrixXd fields;
  solver.SolveBilinear(s.num_cells(), v, v, &fields);
  ASSERT_EQ(fields.rows(), s.num_cells());
  ASSERT_EQ(fields.cols(), 2);
  const long cold = solver.stats().iterations;
  const Eigen::MatrixXd again = solver.SolveBilinear(s.num_cells(), v, v, &fields);
  EXPECT_LT(solver.stats().iterations - cold, cold / 2);  // started at the solution
  EXPECT_LT(MaxRelative(again, DenseBilinear(s, v, v)), kPfmgTol);
}

// ---- FieldSolver::SolveTransfer against the full-potential readings ------------------------
// (the plain scheme, TransferMethod::kGrid, whose R is a bilinear form of the grid operator)

FieldSpec GridSpec(const Eigen::Vector3d& size, double h, double sigma, bool two_d = false) {
  FieldSpec spec = testing::TankSpec(size, h, sigma, two_d);
  spec.method = TransferMethod::kGrid;
  return spec;
}

std::vector<ElectrodePair> Dipoles() {
  return {Pair("A", {0.031, 0.043, 0.052}, {0.061, 0.047, 0.048}),
          Pair("B", {0.253, 0.083, 0.071}, {0.262, 0.131, 0.064}),
          Pair("C", {0.152, 0.142, 0.021}, {0.181, 0.146, 0.033})};
}
std::vector<ElectrodePair> Receivers() {
  return {Pair("R1", {0.104, 0.021, 0.099}, {0.143, 0.031, 0.094}),
          Pair("R2", {0.221, 0.052, 0.041}, {0.236, 0.101, 0.052}),
          Pair("R3", {0.045, 0.121, 0.081}, {0.083, 0.135, 0.075}),
          Pair("R4", {0.271, 0.141, 0.031}, {0.281, 0.112, 0.036})};
}

std::vector<Shape> Obstacles(double shift) {
  return {testing::Sphere("rock", {0.12 + shift, 0.07, 0.05}, 0.025, 0.0),
          testing::Box("hull", {0.2, 0.1 - shift, 0.06}, {0.03, 0.015, 0.02}, 50.0)};
}

// What SolveTransfer computed before it read bilinear forms: a full potential per emitter
// (SolveCellCurrents), then phi(R+) - phi(R-) from the trilinear stencils.
struct Reference {
  Eigen::MatrixXd R;
  Eigen::VectorXd self_R_grid;
};
Reference FullPotentialReadings(FieldSolver& solver,
                                const std::vector<ElectrodePair>& emitters,
                                const std::vector<ElectrodePair>& receivers) {
  const int n = static_cast<int>(solver.model().grid.num_cells());
  const int ne = static_cast<int>(emitters.size()), nr = static_cast<int>(receivers.size());
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, ne);
  for (int e = 0; e < ne; ++e) {
    for (auto [c, w] : solver.Stencil(emitters[e].plus).terms) q(c, e) += w;
    for (auto [c, w] : solver.Stencil(emitters[e].minus).terms) q(c, e) -= w;
  }
  const Eigen::MatrixXd phi = solver.SolveCellCurrents(q);
  auto read = [&](const ElectrodePair& p, int e) {
    double v = 0;
    for (auto [c, w] : solver.Stencil(p.plus).terms) v += w * phi(c, e);
    for (auto [c, w] : solver.Stencil(p.minus).terms) v -= w * phi(c, e);
    return v;
  };
  Reference ref{Eigen::MatrixXd(nr, ne), Eigen::VectorXd(ne)};
  for (int e = 0; e < ne; ++e) {
    for (int r = 0; r < nr; ++r) ref.R(r, e) = read(receivers[r], e);
    ref.self_R_grid[e] = read(emitters[e], e);
  }
  return ref;
}

// Two direct solves with the same factor (or the same cold-started PCG iterations) differ
// in rounding only: summation order of the readings and of the triangular solves.
constexpr double kSamePathTol = 1e-12;

void ExpectTransferLikeFullPotentials(FieldSolver& solver, const std::string& what) {
  const TransferResult t = solver.SolveTransfer(Dipoles(), Receivers());
  const Reference ref = FullPotentialReadings(solver, Dipoles(), Receivers());
  const double scale = ref.self_R_grid.cwiseAbs().maxCoeff();
  EXPECT_LT((t.R - ref.R).cwiseAbs().maxCoeff() / scale, kSamePathTol) << what;
  EXPECT_LT((t.self_R_grid - ref.self_R_grid).cwiseAbs().maxCoeff() / scale, kSamePathTol) << what;
}

TEST(SolveTransfer, CholmodReadingsEqualTheFullPotentialReadingsIn3D) {
  FieldSolver solver(GridSpec({0.3, 0.16, 0.12}, 0.01, 0.05));
  solver.Update(Obstacles(0));
  ExpectTransferLikeFullPotentials(solver, "setup");
  solver.Update(Obstacles(0.013));  // a refactorisation (3D)
  ExpectTransferLikeFullPotentials(solver, "refactor");
  EXPECT_GT(solver.solver_stats().sparse_solves, 0);
}

TEST(SolveTransfer, CholmodReadingsEqualTheFullPotentialReadingsIn2DThroughUpdowns) {
  FieldSolver solver(GridSpec({0.3, 0.16, 0.12}, 0.005, 0.5, true));
  for (int step = 0; step < 6; ++step) {
    solver.Update(Obstacles(0.0021 * step));  // moves of under half a cell
    ExpectTransferLikeFullPotentials(solver, "step " + std::to_string(step));
  }
  EXPECT_GE(solver.solver_stats().low_rank_updates, 4);
}

TEST(SolveTransfer, PfmgReadingsEqualTheFullPotentialReadings) {
  for (bool two_d : {true, false}) {
    FieldSpec spec = GridSpec({0.3, 0.16, 0.12}, 0.01, 0.05, two_d);
    spec.solver_factory = [](const FaceSystem&) -> std::unique_ptr<LinearSolver> {
      return std::make_unique<PfmgSolver>();
    };
    FieldSolver solver(spec);
    solver.Update(Obstacles(0));
    ExpectTransferLikeFullPotentials(solver, two_d ? "2D" : "3D");
    EXPECT_EQ(solver.solver_stats().sparse_solves, 0);
  }
}

}  // namespace
}  // namespace shoal::field
