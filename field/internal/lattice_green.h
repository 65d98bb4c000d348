#pragma once
/// Lattice Green's functions of the unit-spacing finite-difference Laplacians, used by the
/// electrodes' sub-grid self-resistance correction (field_solver.h).

namespace shoal::field::internal {

/// G3(l, m, n) of the 7-point Laplacian on the infinite simple cubic lattice:
/// 6 G(0) - sum of the 6 neighbours = delta, G -> 0 at infinity. Evaluated from
/// G = int_0^inf exp(-6 t) I_l(2t) I_m(2t) I_n(2t) dt (Watson; Maradudin et al. 1960) by
/// Gauss-Legendre quadrature with an asymptotic tail, relative accuracy ~1e-9.
/// |l|, |m|, |n| <= 4. G3(0, 0, 0) = 0.2527310098 (Watson's integral / 6).
double LatticeGreen3(int l, int m, int n);

/// D2(l, m) = G2(0, 0) - G2(l, m) of the 5-point Laplacian on the square lattice, for
/// |l|, |m| <= 1: 0, 1/4 (edge neighbour) and 1/pi (diagonal). Exact values.
double LatticeGreenDifference2(int l, int m);

/// The far-field constant of the square lattice: G2(0) - G2(r) -> (ln r + kLattice2Offset)
/// / (2 pi) as r -> infinity, kLattice2Offset = gamma + 1.5 ln 2 = 1.6169...
inline constexpr double kLattice2Offset = 0.57721566490153286 + 1.5 * 0.69314718055994531;

}  // namespace shoal::field::internal
