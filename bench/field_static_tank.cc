// The static tank benchmark against a user's alternative (bench/report_freefem.sh, which
// also runs the FreeFEM script bench/baselines/tank_static.edp on the same problem).
//
// Problem: the insulating box tank 0.6 x 0.3 x 0.3 m of water (0.05 S/m), an emitter dipole
// E- = (0.15, 0.15, 0.15), E+ = (0.225, 0.15, 0.15) m and a collinear receiver dipole
// R- = (0.30, 0.15, 0.15), R+ = (0.375, 0.15, 0.15) m (pair centres 15 cm apart). The exact
// transfer resistance R = phi(R+) - phi(R-) per ampere comes from the Neumann Green's
// function of the box (tests/field/internal/neumann_box_green.h), not from shoal.
//
//   field_static_tank --exact                  # prints "EXACT <R>"
//   field_static_tank --solver cholmod 0.0125 0.0075   # one RESULT line per cell size h [m]
//                                                      # and one AUTO line: the automatic choice
//   field_static_tank --solver multigrid --tol 1e-6 0.0025  # iterative relative tolerance
//                                                           # (default: the solver's own)
//
// Every RESULT line: tool, solver, h, cells, R, relative error, and the wall and CPU (all
// threads) seconds from building the grid to the transfer resistance (grid + rasterised
// conductivity map + operator + factorisation or multigrid setup + solve + read-out), measured
// inside the process, so process start-up is excluded. Plain solve: field/ has no
// homogeneous-tank calibration, so none is applied.

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/error.h"
#include "field/field_solver.h"
#include "field/grid.h"
#include "field/solver_strategy.h"
#include "tests/field/internal/neumann_box_green.h"

namespace {

using shoal::field::Electrode;
using shoal::field::ElectrodePair;

const Eigen::Vector3d kTank(0.6, 0.3, 0.3);  // [m]
constexpr double kSigma = 0.05;              // [S/m]
const Eigen::Vector3d kEminus(0.15, 0.15, 0.15), kEplus(0.225, 0.15, 0.15);
const Eigen::Vector3d kRminus(0.30, 0.15, 0.15), kRplus(0.375, 0.15, 0.15);

ElectrodePair MakePair(const std::string& name,
                       const Eigen::Vector3d& plus,
                       const Eigen::Vector3d& minus) {
  Electrode p, m;
  p.name = name + "+";
  p.p_W = plus;
  m.name = name + "-";
  m.p_W = minus;
  return {name, p, m};
}

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double ExactR() {
  return shoal::field::testing::NeumannBoxTransfer(kTank, kSigma, kEplus, kEminus, kRplus, kRminus);
}

int Run(int argc, char** argv) {
  std::string solver = "cholmod";
  double tol = 0;  // iterative solvers' ||r|| / ||b||; 0 = each solver's automatic one
  std::vector<double> hs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--exact") {
      std::printf("EXACT %.12g\n", ExactR());
      return 0;
    }
    if (arg == "--solver" && i + 1 < argc) {
      solver = argv[++i];
      continue;
    }
    if (arg == "--tol" && i + 1 < argc) {
      const std::string value = argv[++i];
      char* end = nullptr;
      tol = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !(tol > 0 && tol < 1)) {
        throw shoal::InputError("field_static_tank: --tol " + value + "; must be in (0, 1)");
      }
      continue;
    }
    char* end = nullptr;
    const double h = std::strtod(arg.c_str(), &end);
    if (end == arg.c_str() || *end != '\0' || !(h > 0)) {
      throw shoal::InputError(
          "field_static_tank: argument '" + arg +
          "' is not a positive cell size [m] (or --exact, --solver NAME, --tol X)");
    }
    hs.push_back(h);
  }
  shoal::field::SolverStrategyOptions options;
  options.kind = shoal::field::ParseSolverKind(solver, {"field_static_tank --solver", 0, 0});
  options.changed_cells_per_update = 0;   // static geometry: nothing moves
  options.rhs_per_update = 1;             // one emitter pair
  options.pfmg.relative_tolerance = tol;  // validated by MakeSolverFactory (InputError)
  options.multigrid.relative_tolerance = tol;
  const double exact = ExactR();
  const ElectrodePair emitter = MakePair("E", kEplus, kEminus);
  const ElectrodePair receiver = MakePair("R", kRplus, kRminus);
  for (double h : hs) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = CpuSeconds();
    shoal::field::FieldSpec spec;
    spec.grid = shoal::field::MakeTankGrid(Eigen::Vector3d::Zero(), kTank, h, false,
                                           {"field_static_tank h", 0, 0});
    spec.water_conductivity = kSigma;
    spec.solver_factory = shoal::field::MakeSolverFactory(options);
    shoal::field::FieldSolver field(spec);
    field.Update({});
    const shoal::field::TransferResult t = field.SolveTransfer({emitter}, {receiver});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = CpuSeconds() - cpu0;
    const double r = t.R(0, 0);
    const shoal::field::SolverChoice choice =
        shoal::field::ChooseSolver(options, spec.grid.nx, spec.grid.ny, spec.grid.nz);
    std::printf("RESULT shoal %s h %.6g cells %lld R %.12g rel_err %.3e wall %.4f cpu %.4f\n",
                shoal::field::ToString(choice.kind).c_str(), h,
                static_cast<long long>(spec.grid.num_cells()), r, r / exact - 1, wall, cpu);
    // What the automatic strategy would pick for this grid (static geometry, one RHS).
    shoal::field::SolverStrategyOptions auto_options = options;
    auto_options.kind = shoal::field::SolverKind::kAuto;
    std::printf("AUTO %s\n",
                shoal::field::ChooseSolver(auto_options, spec.grid.nx, spec.grid.ny, spec.grid.nz)
                    .reason.c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const shoal::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const shoal::NumericalError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  }
}
