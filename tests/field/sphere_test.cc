// Spheres against closed forms: an insulating sphere and conducting ones (10, 100 and 1e4 x
// water) in a uniform field (perturbation E0 K a^3 cos(theta) / r^2, K = (s1 - s0) /
// (s1 + 2 s0)) and near a point source and sink (the Legendre series). Radius a = 6 cells.
//
// Quarter domain: the sphere's centre lies on the tank edge y = z = 0, whose two walls are
// the symmetry planes of the full problem (zero normal current = mirror symmetry), so the
// 64 x 32 x 32 grid stands for a 64^3 domain. Sources on the edge get the clamped stencil,
// which is the mirrored trilinear stencil: current I in the quarter is 4 I in full space.
// The perturbation is (with sphere) - (without), both solved on the same grid. Both drives
// are odd under the reflection x -> 2 x_c - x (as are grid and sphere), so the perturbation
// is odd up to the constant the ground tie adds; it is read as (p(x) - p(x'))/2 with x' the
// mirror point, which removes that constant.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/neumann_box_green.h"

namespace shoal::field {
namespace {

constexpr double kH = 0.01;
constexpr double kA = 6 * kH;            // sphere radius, 6 cells
constexpr double kSigma0 = 0.05;         // water [S/m]
constexpr double kXc = 0.32;             // centre x; y = z = 0
constexpr double kBarCurrent = 1.0;      // [A] through the quarter tank
constexpr double kSourceCurrent = 0.25;  // [A] in the quarter = 1 A in full space
constexpr double kB = 2 * kA;            // source / sink distance from the centre
const Eigen::Vector3d kTank(0.64, 0.32, 0.32);

double Legendre(int n, double x) { return std::legendre(n, x); }

// Perturbation of a unit point source at distance b on direction u_s, at point p (r > a):
// sum_n n (s0 - s1) / (n s1 + (n + 1) s0) a^{2n+1} / (b^{n+1} r^{n+1}) P_n(cos gamma) / (4 pi s0).
// Terms n >= n_min only.
double SourcePerturbation(double sigma1,
                          const Eigen::Vector3d& source,
                          const Eigen::Vector3d& p,
                          int n_min) {
  const double r = p.norm(), b = source.norm();
  const double c = p.dot(source) / (r * b);
  double sum = 0;
  for (int n = n_min; n <= 60; ++n) {
    sum += n * (kSigma0 - sigma1) / (n * sigma1 + (n + 1) * kSigma0) * std::pow(kA, 2 * n + 1) /
           std::pow(b * r, n + 1) * Legendre(n, c);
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

const std::vector<Sample> kUniformSamples = {{1.25, 0},  {1.5, 0},  {2, 0},  {3, 0},
                                             {1.25, 45}, {1.5, 45}, {2, 45}, {1.5, 70}};
const std::vector<Sample> kSourceSamples = {{1.25, 30}, {1.5, 45},  {1.5, 60},
                                            {2.5, 60},  {1.25, 80}, {3, 30}};

// Walls. The free-space closed forms are corrected for the tank's walls where that is
// not negligible, with the quarter box's Neumann Green's function G_q (a source on the edge
// is 4 coincident mirror sources: a full-space unit source is G_q / 4):
// - the sphere's dipole response (moment p, potential p cos(theta) / (4 pi r^2) in free space)
//   radiates with the walls' images: sigma0 p d/dx' G_q(x, x_c) / 4;
// - those images act back on the sphere (re-polarisation): p = 4 pi K a^3 (E + alpha p),
//   alpha = the image field at the centre per unit moment;
// - for the point sources, the incident field E at the centre is taken from G_q (the
//   sources' wall images add a nearly uniform ~5% there); the n >= 2 terms of the Legendre
//   series stay free-space (their image corrections are O((a / 52 h)^5)).

// Potential of a unit dipole (moment 1 along x at the centre) with the walls' images.
double BoxDipole(const Eigen::Vector3d& p_W) {
  constexpr double kStep = 1e-4;  // [m] central difference of the smooth G in x'
  const Eigen::Vector3d c(kXc, 0, 0), dx(kStep, 0, 0);
  const double dg = (testing::NeumannBoxGreen(kTank, kSigma0, p_W, c + dx) -
                     testing::NeumannBoxGreen(kTank, kSigma0, p_W, c - dx)) /
                    (2 * kStep);
  return kSigma0 * dg / 4;
}

// Image field at the centre per unit dipole moment (x component).
double ImageFieldPerMoment() {
  constexpr double kEps = 0.02;  // [m] the image potential is smooth over the sphere
  auto image = [](double dx) {
    return BoxDipole({kXc + dx, 0, 0}) - (dx > 0 ? 1 : -1) / (4 * std::numbers::pi * dx * dx);
  };
  return -(image(kEps) - image(-kEps)) / (2 * kEps);
}

// Self-consistent dipole moment of the sphere in the incident field e_x at its centre.
double DipoleMoment(double k, double e_x) {
  const double polarisability = 4 * std::numbers::pi * k * kA * kA * kA;
  return polarisability * e_x / (1 - polarisability * ImageFieldPerMoment());
}

double UniformFieldReference(double e0, double k, const Eigen::Vector3d& p_W) {
  return DipoleMoment(k, e0) * BoxDipole(p_W);
}

// Conductor contrasts tested (sigma1 / sigma0): low, the main case, and the default cap.
constexpr double kContrasts[3] = {10, 100, 1e4};

struct Potentials {
  Eigen::MatrixXd with_insulator, without;  // columns: bar, dipole
  Eigen::MatrixXd with_conductor[3];        // per kContrasts entry
};

class Spheres : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    FieldSpec spec = testing::TankSpec(kTank, kH, kSigma0);
    solver_ = new FieldSolver(spec);
    solver_->Update({});
    const Grid& g = solver_->model().grid;
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(g.num_cells(), 2);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) {
        q(g.CellIndex(0, j, k), 0) = kBarCurrent / (g.ny * g.nz);
        q(g.CellIndex(g.nx - 1, j, k), 0) = -kBarCurrent / (g.ny * g.nz);
      }
    for (auto [c, w] : solver_->Stencil(testing::At("src", {kXc + kB, 0, 0})).terms)
      q(c, 1) += kSourceCurrent * w;
    for (auto [c, w] : solver_->Stencil(testing::At("snk", {kXc - kB, 0, 0})).terms)
      q(c, 1) -= kSourceCurrent * w;
    phi_.without = solver_->SolveCellCurrents(q);
    solver_->Update({testing::Sphere("insulator", {kXc, 0, 0}, kA, 0.0)});
    phi_.with_insulator = solver_->SolveCellCurrents(q);
    for (int c = 0; c < 3; ++c) {
      solver_->Update({testing::Sphere("conductor", {kXc, 0, 0}, kA, kContrasts[c] * kSigma0)});
      phi_.with_conductor[c] = solver_->SolveCellCurrents(q);
    }
  }
  static void TearDownTestSuite() { delete solver_; }

  // Numerical perturbation at p for drive column `col`: odd part about x = x_c.
  static double Perturbation(const Eigen::MatrixXd& with, int col, const Eigen::Vector3d& p) {
    auto read = [&](const Eigen::Vector3d& q) {
      double v = 0;
      for (auto [c, w] : solver_->Stencil(testing::At("p", q)).terms) {
        v += w * (with(c, col) - phi_.without(c, col));
      }
      return v;
    };
    const Eigen::Vector3d mirror(2 * kXc - p.x(), p.y(), p.z());
    return 0.5 * (read(p) - read(mirror));
  }

  // Max over samples of |num - exact| / |exact amplitude at that radius|, uniform field.
  // Samples with r >= r_min_over_a only.
  static double UniformFieldError(const Eigen::MatrixXd& with,
                                  double sigma1,
                                  bool print,
                                  double r_min_over_a) {
    const double e0 = kBarCurrent / (kTank.y() * kTank.z()) / kSigma0;
    const double k = (sigma1 - kSigma0) / (sigma1 + 2 * kSigma0);
    double worst = 0;
    for (const Sample& s : kUniformSamples) {
      if (s.r_over_a < r_min_over_a) continue;
      const Eigen::Vector3d pc = s.p_C();
      const double r = pc.norm();
      const double exact = UniformFieldReference(e0, k, s.p_W());
      const double amplitude = e0 * std::abs(k) * kA * kA * kA / (r * r);
      const double err = (Perturbation(with, 0, s.p_W()) - exact) / amplitude;
      if (print) {
        std::printf("  r/a %.2f theta %5.1f: perturbation %+.5e V, error %+.2e\n", s.r_over_a,
                    s.theta_deg, exact, err);
      }
      worst = std::max(worst, std::abs(err));
    }
    return worst;
  }

  // Max over samples with r >= r_min_over_a of |num - exact| / (largest |exact|).
  static double SourceError(const Eigen::MatrixXd& with,
                            double sigma1,
                            bool print,
                            double r_min_over_a) {
    const Eigen::Vector3d src(kB, 0, 0), snk(-kB, 0, 0);
    const double full = 4 * kSourceCurrent;
    const double k = (sigma1 - kSigma0) / (sigma1 + 2 * kSigma0);
    // Incident field at the centre with the walls, from the quarter-box potential.
    constexpr double kEps = 2e-3;  // [m]; O((kEps / b)^2) ~ 3e-4 difference error
    auto incident = [](double x) {
      const Eigen::Vector3d p(x, 0, 0);
      return kSourceCurrent * (testing::NeumannBoxGreen(kTank, kSigma0, p, {kXc + kB, 0, 0}) -
                               testing::NeumannBoxGreen(kTank, kSigma0, p, {kXc - kB, 0, 0}));
    };
    const double e_x = -(incident(kXc + kEps) - incident(kXc - kEps)) / (2 * kEps);
    const double moment = DipoleMoment(k, e_x);
    std::vector<double> exact, num;
    double scale = 0;
    for (const Sample& s : kSourceSamples) {
      exact.push_back(full * (SourcePerturbation(sigma1, src, s.p_C(), 2) -
                              SourcePerturbation(sigma1, snk, s.p_C(), 2)) +
                      moment * BoxDipole(s.p_W()));
      num.push_back(Perturbation(with, 1, s.p_W()));
      scale = std::max(scale, std::abs(exact.back()));
    }
    double worst = 0;
    for (size_t i = 0; i < exact.size(); ++i) {
      if (kSourceSamples[i].r_over_a < r_min_over_a) continue;
      const double err = (num[i] - exact[i]) / scale;
      if (print) {
        std::printf("  r/a %.2f theta %5.1f: perturbation %+.5e V, error %+.2e\n",
                    kSourceSamples[i].r_over_a, kSourceSamples[i].theta_deg, exact[i], err);
      }
      worst = std::max(worst, std::abs(err));
    }
    return worst;
  }

  static FieldSolver* solver_;
  static Potentials phi_;
};
FieldSolver* Spheres::solver_ = nullptr;
Potentials Spheres::phi_;

// Insulators: open-area fractions at radius/h = 6 plus the neglected O((a / 52 h)^5)
// image terms: 1% from r = 1.5 a (the bound; measured <= 0.54%), 2% at 1.25 a
// (1.5 cells from the surface; measured 1.6%).
constexpr double kInsulatorTol = 1e-2, kInsulatorNearTol = 2e-2;
// Conductors (10, 100, 1e4 x water; the face rule of conductivity_map.h): the same 1% from
// r = 1.5 a (measured <= 0.79%, at contrast 10); 3% at 1.25 a, 1.5 cells from the surface,
// where the trilinear read-out of the steep near field alone is 1.6% off (the insulator's
// error there) and the near-surface field adds its own (measured 2.7% at contrast 10,
// 1.9% at 100, 1.7% at 1e4).
constexpr double kConductorTol = 1e-2, kConductorNearTol = 3e-2;

TEST_F(Spheres, InsulatingSphereInAUniformField) {
  std::printf("insulating sphere, uniform field:\n");
  EXPECT_LT(UniformFieldError(phi_.with_insulator, 0.0, true, 1.5), kInsulatorTol);
  EXPECT_LT(UniformFieldError(phi_.with_insulator, 0.0, false, 1.25), kInsulatorNearTol);
}

TEST_F(Spheres, ConductingSpheresInAUniformField) {
  for (int c = 0; c < 3; ++c) {
    const double sigma1 = kContrasts[c] * kSigma0;
    std::printf("conducting sphere (%g x water), uniform field:\n", kContrasts[c]);
    EXPECT_LT(UniformFieldError(phi_.with_conductor[c], sigma1, true, 1.5), kConductorTol)
        << "contrast " << kContrasts[c];
    EXPECT_LT(UniformFieldError(phi_.with_conductor[c], sigma1, false, 1.25), kConductorNearTol)
        << "contrast " << kContrasts[c];
  }
}

TEST_F(Spheres, InsulatingSphereNearAPointSourceMatchesTheLegendreSeries) {
  std::printf("insulating sphere, source and sink at 2a:\n");
  EXPECT_LT(SourceError(phi_.with_insulator, 0.0, true, 0.0), kInsulatorTol);
}

TEST_F(Spheres, ConductingSpheresNearAPointSourceMatchTheLegendreSeries) {
  for (int c = 0; c < 3; ++c) {
    const double sigma1 = kContrasts[c] * kSigma0;
    std::printf("conducting sphere (%g x water), source and sink at 2a:\n", kContrasts[c]);
    EXPECT_LT(SourceError(phi_.with_conductor[c], sigma1, true, 1.5), kConductorTol)
        << "contrast " << kContrasts[c];
    EXPECT_LT(SourceError(phi_.with_conductor[c], sigma1, false, 1.25), kConductorNearTol)
        << "contrast " << kContrasts[c];
  }
}

}  // namespace
}  // namespace shoal::field
