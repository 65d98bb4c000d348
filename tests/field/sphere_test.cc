// Spheres against closed forms: an insulating and a conducting sphere in a uniform field
// (perturbation E0 K a^3 cos(theta) / r^2, K = (s1 - s0) / (s1 + 2 s0)) and near a point
// source and sink (the Legendre series). Radius a = 6 cells.
//
// Quarter domain: the sphere's centre lies on the tank edge y = z = 0, whose two walls are
// the symmetry planes of the full problem (zero normal current = mirror symmetry), so the
// 64 x 32 x 32 grid stands for a 64^3 domain. Sources on the edge get the clamped stencil,
// which is the mirrored trilinear stencil: current I in the quarter is 4 I in full space.
// The perturbation is (with sphere) - (without), both solved on the same grid.

#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

constexpr double kH = 0.01;
constexpr double kA = 6 * kH;             // sphere radius, 6 cells
constexpr double kSigma0 = 0.05;          // water [S/m]
constexpr double kXc = 0.32;              // centre x; y = z = 0
constexpr double kBarCurrent = 1.0;       // [A] through the quarter tank
constexpr double kSourceCurrent = 0.25;   // [A] in the quarter = 1 A in full space
constexpr double kB = 2 * kA;             // source / sink distance from the centre
const Eigen::Vector3d kTank(0.64, 0.32, 0.32);

double Legendre(int n, double x) { return std::legendre(n, x); }

// Perturbation of a unit point source at distance b on direction u_s, at point p (r > a):
// sum_n n (s0 - s1) / (n s1 + (n + 1) s0) a^{2n+1} / (b^{n+1} r^{n+1}) P_n(cos gamma) / (4 pi s0).
double SourcePerturbation(double sigma1, const Eigen::Vector3d& source, const Eigen::Vector3d& p) {
  const double r = p.norm(), b = source.norm();
  const double c = p.dot(source) / (r * b);
  double sum = 0;
  for (int n = 1; n <= 60; ++n) {
    sum += n * (kSigma0 - sigma1) / (n * sigma1 + (n + 1) * kSigma0) *
           std::pow(kA, 2 * n + 1) / std::pow(b * r, n + 1) * Legendre(n, c);
  }
  return sum / (4 * std::numbers::pi * kSigma0);
}

struct Sample {
  double r_over_a, theta_deg;
  Eigen::Vector3d p_W() const {
    const double t = theta_deg * std::numbers::pi / 180, r = r_over_a * kA;
    return {kXc + r * std::cos(t), r * std::sin(t), 0.0};
  }
  Eigen::Vector3d p_C() const { return p_W() - Eigen::Vector3d(kXc, 0, 0); }  // from centre
};

const std::vector<Sample> kUniformSamples = {{1.25, 0}, {1.5, 0}, {2, 0}, {3, 0},
                                             {1.5, 45}, {2, 45}, {1.5, 135}, {1.5, 180}};
const std::vector<Sample> kSourceSamples = {{1.5, 45}, {1.5, 90}, {1.5, 135}, {2.5, 60},
                                            {2.5, 90}, {1.25, 90}};

struct Potentials {
  Eigen::MatrixXd with_insulator, with_conductor, without;  // columns: bar, dipole
};

class Spheres : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    solver_ = new FieldSolver(testing::TankSpec(kTank, kH, kSigma0));
    solver_->Update({});
    const Grid& g = solver_->model().grid;
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(g.num_cells(), 2);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) {
        q(g.CellIndex(0, j, k), 0) = kBarCurrent / (g.ny * g.nz);
        q(g.CellIndex(g.nx - 1, j, k), 0) = -kBarCurrent / (g.ny * g.nz);
      }
    for (auto [c, w] : solver_->Stencil(testing::At("src", {kXc + kB, 0, 0})).terms) q(c, 1) += kSourceCurrent * w;
    for (auto [c, w] : solver_->Stencil(testing::At("snk", {kXc - kB, 0, 0})).terms) q(c, 1) -= kSourceCurrent * w;
    phi_.without = solver_->SolveCellCurrents(q);
    solver_->Update({testing::Sphere("insulator", {kXc, 0, 0}, kA, 0.0)});
    phi_.with_insulator = solver_->SolveCellCurrents(q);
    solver_->Update({testing::Sphere("conductor", {kXc, 0, 0}, kA, kSigmaConductor)});
    phi_.with_conductor = solver_->SolveCellCurrents(q);
  }
  static void TearDownTestSuite() { delete solver_; }

  // Numerical perturbation at p for drive column `col`.
  static double Perturbation(const Eigen::MatrixXd& with, int col, const Eigen::Vector3d& p) {
    double v = 0;
    for (auto [c, w] : solver_->Stencil(testing::At("p", p)).terms) {
      v += w * (with(c, col) - phi_.without(c, col));
    }
    return v;
  }

  // Max over samples of |num - exact| / |exact amplitude at that radius|, uniform field.
  static double UniformFieldError(const Eigen::MatrixXd& with, double sigma1, bool print) {
    const double e0 = kBarCurrent / (kTank.y() * kTank.z()) / kSigma0;
    const double k = (sigma1 - kSigma0) / (sigma1 + 2 * kSigma0);
    double worst = 0;
    for (const Sample& s : kUniformSamples) {
      const Eigen::Vector3d pc = s.p_C();
      const double r = pc.norm();
      const double exact = e0 * k * kA * kA * kA * (pc.x() / r) / (r * r);
      const double amplitude = e0 * std::abs(k) * kA * kA * kA / (r * r);
      const double err = (Perturbation(with, 0, s.p_W()) - exact) / amplitude;
      if (print) std::printf("  r/a %.2f theta %5.1f: perturbation %+.5e V, error %+.2e\n", s.r_over_a, s.theta_deg, exact, err);
      worst = std::max(worst, std::abs(err));
    }
    return worst;
  }

  static double SourceError(const Eigen::MatrixXd& with, double sigma1, bool print) {
    const Eigen::Vector3d src(kB, 0, 0), snk(-kB, 0, 0);
    const double full = 4 * kSourceCurrent;
    std::vector<double> exact, num;
    double scale = 0;
    for (const Sample& s : kSourceSamples) {
      exact.push_back(full * (SourcePerturbation(sigma1, src, s.p_C()) -
                              SourcePerturbation(sigma1, snk, s.p_C())));
      num.push_back(Perturbation(with, 1, s.p_W()));
      scale = std::max(scale, std::abs(exact.back()));
    }
    double worst = 0;
    for (size_t i = 0; i < exact.size(); ++i) {
      const double err = (num[i] - exact[i]) / scale;
      if (print) std::printf("  r/a %.2f theta %5.1f: perturbation %+.5e V, error %+.2e\n", kSourceSamples[i].r_over_a, kSourceSamples[i].theta_deg, exact[i], err);
      worst = std::max(worst, std::abs(err));
    }
    return worst;
  }

  static constexpr double kSigmaConductor = 100 * kSigma0;
  static FieldSolver* solver_;
  static Potentials phi_;
};
FieldSolver* Spheres::solver_ = nullptr;
Potentials Spheres::phi_;

// Sub-cell volume/area fractions at radius/h = 6 plus the walls' images (the nearest 32
// cells away: ~(a / 64 h)^3 ~ 1e-3 of the perturbation): 1% (the bound).
constexpr double kSphereTol = 1e-2;

TEST_F(Spheres, InsulatingSphereInAUniformField) {
  std::printf("insulating sphere, uniform field:\n");
  EXPECT_LT(UniformFieldError(phi_.with_insulator, 0.0, true), kSphereTol);
}

TEST_F(Spheres, ConductingSphereInAUniformField) {
  std::printf("conducting sphere (100 x water), uniform field:\n");
  EXPECT_LT(UniformFieldError(phi_.with_conductor, kSigmaConductor, true), kSphereTol);
}

TEST_F(Spheres, InsulatingSphereNearAPointSourceMatchesTheLegendreSeries) {
  std::printf("insulating sphere, source and sink at 2a:\n");
  EXPECT_LT(SourceError(phi_.with_insulator, 0.0, true), kSphereTol);
}

TEST_F(Spheres, ConductingSphereNearAPointSourceMatchesTheLegendreSeries) {
  std::printf("conducting sphere, source and sink at 2a:\n");
  EXPECT_LT(SourceError(phi_.with_conductor, kSigmaConductor, true), kSphereTol);
}

}  // namespace
}  // namespace shoal::field
