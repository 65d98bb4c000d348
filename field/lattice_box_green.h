#pragma once
/// The exact discrete response of the homogeneous insulating tank on the solver's grid: the
/// "R_num,hom" of the homogeneous-tank calibration (field/tank_calibration.h).
///
/// Operator. With uniform water every interior face of the grid has conductance g = sigma h
/// (3D; 2D sheet: g = sigma d) and every wall face 0 (field/conductivity_map.h), so the
/// FaceSystem operator is A = g L, where L is the unit-spacing cell-centred Neumann graph
/// Laplacian (7-point in 3D, 5-point in 2D). L is a Kronecker sum of 1D Neumann Laplacians,
/// whose eigenvectors are v_k(i) = cos(pi k (i + 1/2) / n), |v_0|^2 = n, |v_k|^2 = n / 2, with
/// eigenvalues lambda_k = 2 - 2 cos(pi k / n). For sources and readings of zero sum the
/// ground tie does not matter and the response is the pseudo-inverse
///   G = (1 / g) sum_{modes != 0} v v^T / (|v|^2 (lambda_x + lambda_y + lambda_z)).
///
/// Evaluation. The modes of the two "mode axes" are summed explicitly; along the third
/// ("line") axis, the largest one, the sum over its modes is the closed-form 1D Green's
/// function of (-Delta_1D + mu) with Neumann ends, mu = lambda_b + lambda_c > 0:
///   g_mu(i, s) = cosh(t (min + 1/2)) cosh(t (n - max - 1/2)) / (sinh t sinh(n t)),
///   cosh t = 1 + mu / 2,
/// and for mu = 0 (the constant mode of the mode axes) the 1D pseudo-inverse
///   g_0(i, s) = -max(x, s') + (x^2 + s'^2) / (2 n) + n / 3 - 1 / (12 n),  x = i + 1/2, s' = s +
///   1/2.
/// A coupling costs O(n_b n_c) with no truncation: the sum is exact up to rounding. An
/// electrode's per-mode transforms are computed once (Modes) and reused for every partner, and
/// the exponentials exp(-t_m d), d = 0..2 n, are tabulated once per grid (when the table has at
/// most kMaxExpTableEntries entries; larger grids evaluate them per coupling).

#include <array>
#include <utility>
#include <vector>

#include "field/grid.h"

namespace shoal::field {

/// (cell index, weight) terms of an electrode's sampling stencil (FieldSolver::Stencil).
using StencilTerms = std::vector<std::pair<int, double>>;

class LatticeBoxGreen {
 public:
  /// Largest exponential table (modes x (2 n_line + 1) doubles, 32 MB).
  static constexpr long kMaxExpTableEntries = long{1} << 22;

  /// The homogeneous tank of `grid` filled with water of conductivity sigma [S/m]. The
  /// exponential table is built if it has at most `max_table_entries` entries (0: never).
  /// Throws InputError if sigma is not positive and finite or the grid is empty.
  LatticeBoxGreen(const Grid& grid, double sigma, long max_table_entries = kMaxExpTableEntries);

  /// Per-mode transforms of one stencil (at most two distinct line-axis indices).
  struct Modes {
    std::array<int, 2> line_index = {0, 0};  ///< line-axis cell indices of the stencil
    int num_lines = 0;                       ///< 1 or 2
    /// Per line index l and mode m: sum of w cos_b(m, i_b) cos_c(m, i_c) over the terms with
    /// that line index. Size num_lines * num_modes, mode-major within a line.
    std::vector<double> q;
  };

  /// Transforms `stencil` (cells of this grid; at most two distinct indices along the line
  /// axis, as a trilinear stencil has). Throws InputError for a cell index outside the grid.
  Modes Transform(const StencilTerms& stencil) const;

  /// w_a^T G w_b [ohm]: the pseudo-inverse coupling of two stencils (zero-mean convention; only
  /// zero-sum combinations of it are physical).
  double Coupling(const Modes& a, const Modes& b) const;

  /// Transfer resistance [ohm] of the homogeneous tank's discrete scheme: reading of
  /// (r_plus - r_minus) per ampere into e_plus and out of e_minus.
  double Transfer(const Modes& e_plus,
                  const Modes& e_minus,
                  const Modes& r_plus,
                  const Modes& r_minus) const;

  int line_axis() const { return line_; }
  int num_modes() const { return static_cast<int>(mu_.size()); }

 private:
  // 1D Green's function along the line axis for mode m between line indices i and s,
  // divided by the mode norms |v_b|^2 |v_c|^2.
  double LineGreen(int m, int i, int s) const;

  Grid grid_;
  double conductance_;         // face conductance g [S]: sigma h (3D) or sigma d (2D)
  int line_ = 0;               // line axis (0..2)
  int b_ = 1, c_ = 2;          // mode axes
  int n_line_ = 1;             // cells along the line axis
  int nb_ = 1, nc_ = 1;        // cells along the mode axes
  std::vector<double> cos_b_;  // cos(pi k (i + 1/2) / n_b), index k * n_b + i
  std::vector<double> cos_c_;  // same for axis c
  std::vector<double> mu_;     // per mode m = kb + nb * kc: lambda_b + lambda_c
  std::vector<double> theta_;  // acosh(1 + mu / 2) (0 for mu = 0)
  std::vector<double> scale_;  // 1 / (|v_b|^2 |v_c|^2 2 sinh(t) (1 - exp(-2 n t))) (mu > 0)
  std::vector<double> exp_;    // exp(-t_m d), index d * num_modes + m; empty if too large
};

}  // namespace shoal::field
