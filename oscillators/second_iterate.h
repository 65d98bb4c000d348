#pragma once
/// The second iterate of the m = 2 one-way coupled system of Sec. II-B (eq:couplSecond).
///
/// The paper's eq:couplSecond contains a typo (y_n^{i+1} inside the nested map). We use the
/// consistent second iterate G = F o F of
///   F(x1, x2) = (f(x1) + k2 x2, f(x2) + k2 x1),   f(x) = x(2 - alpha x - alpha),
/// i.e. the m = 2 ring of network.h with CouplingKind::kNeighbour. G(x) = x has up to
/// 2^2 * 2^2 = 16 solutions (Bezout): the 4 fixed points of F and 12 points of period 2
/// ("16 stationary states" of the paper). They are found by damped complex Newton from many
/// seeded starting points, polished, deduplicated; the stability of each follows from the
/// eigenvalues of the 2x2 Jacobian DG(x) = DF(F(x)) DF(x).

#include <array>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace shoal::osc {

/// Options of the root search.
struct SecondIterateOptions {
  int starts = 400;                 ///< Newton starting points (>= 1)
  double start_radius = 1.5;        ///< starts drawn uniformly in a complex box of this half-size
  int max_newton_iterations = 100;  ///< per start (>= 1)
  double residual_tolerance = 1e-11;  ///< |G(x) - x| accepted as a root
  /// Two roots closer than this are the same root. At a bifurcation point a root is multiple,
  /// Newton converges only linearly and stops ~sqrt(residual_tolerance) = 3e-6 away from it;
  /// 1e-5 merges those copies (and would merge distinct roots closer than 1e-5).
  double distinct_tolerance = 1e-5;
  double real_tolerance = 1e-9;       ///< |Im x| below this: the root is real
  uint64_t seed = 1;                ///< seed of the starting points
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "second_iterate") const;
};

/// One solution of G(x) = x.
struct SecondIterateState {
  std::array<std::complex<double>, 2> x;       ///< (x1, x2)
  bool real = false;                           ///< both |Im| < real_tolerance
  bool fixed_point_of_f = false;               ///< also F(x) = x (period 1)
  std::array<std::complex<double>, 2> eigenvalues;  ///< of DG(x)
  bool stable = false;                         ///< max |lambda| <= 1 (paper's condition)
};

/// F(x) of the m = 2 ring.
Eigen::Vector2d CoupledPairMap(double alpha, double k2, const Eigen::Vector2d& x);
/// G(x) = F(F(x)).
Eigen::Vector2d CoupledPairSecondIterate(double alpha, double k2, const Eigen::Vector2d& x);
/// DG(x) = DF(F(x)) DF(x), DF = [[f'(x1), k2], [k2, f'(x2)]].
Eigen::Matrix2d CoupledPairSecondIterateJacobian(double alpha, double k2,
                                                 const Eigen::Vector2d& x);

/// All distinct solutions found (at most 16), real ones first, each sorted by (Re x1, Re x2).
/// Throws shoal::InputError on non-finite alpha/k2 or invalid options.
std::vector<SecondIterateState> CoupledPairStationaryStates(
    double alpha, double k2, const SecondIterateOptions& options = {});

}  // namespace shoal::osc
