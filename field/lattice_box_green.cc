#include "field/lattice_box_green.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"

namespace shoal::field {
namespace {
constexpr double kPi = std::numbers::pi;

// cos(pi k (i + 1/2) / n) for k, i in [0, n), index k * n + i.
std::vector<double> CosineTable(int n) {
  std::vector<double> t(static_cast<size_t>(n) * n);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i)
      t[static_cast<size_t>(k) * n + i] = std::cos(kPi * k * (i + 0.5) / n);
  }
  return t;
}

// Eigenvalue 2 - 2 cos(pi k / n) of the 1D Neumann Laplacian, in the cancellation-free form.
double Eigenvalue(int k, int n) {
  const double s = std::sin(kPi * k / (2.0 * n));
  return 4 * s * s;
}
}  // namespace

LatticeBoxGreen::LatticeBoxGreen(const Grid& grid, double sigma, long max_table_entries)
    : grid_(grid) {
  if (!(std::isfinite(sigma) && sigma > 0)) {
    throw InputError(
        fmt::format("LatticeBoxGreen: conductivity {} S/m must be positive and finite", sigma));
  }
  if (grid.nx < 1 || grid.ny < 1 || grid.nz < 1 || !(grid.h > 0)) {
    throw InputError(fmt::format("LatticeBoxGreen: empty grid {}x{}x{} (h = {} m)", grid.nx,
                                 grid.ny, grid.nz, grid.h));
  }
  conductance_ = sigma * (grid.is_2d() ? grid.sheet_depth : grid.h);
  // The line axis is the longest one: the explicit mode sum then has the fewest terms.
  const std::array<int, 3> n = {grid.nx, grid.ny, grid.nz};
  line_ = static_cast<int>(std::max_element(n.begin(), n.end()) - n.begin());
  b_ = (line_ + 1) % 3;
  c_ = (line_ + 2) % 3;
  n_line_ = n[line_];
  nb_ = n[b_];
  nc_ = n[c_];
  cos_b_ = CosineTable(nb_);
  cos_c_ = CosineTable(nc_);
  const int modes = nb_ * nc_;
  mu_.resize(modes);
  theta_.resize(modes);
  scale_.resize(modes);
  for (int kc = 0; kc < nc_; ++kc) {
    for (int kb = 0; kb < nb_; ++kb) {
      const int m = kb + nb_ * kc;
      const double norm = (kb == 0 ? nb_ : 0.5 * nb_) * (kc == 0 ? nc_ : 0.5 * nc_);
      mu_[m] = Eigenvalue(kb, nb_) + Eigenvalue(kc, nc_);
      if (m == 0) {
        theta_[m] = 0;
        scale_[m] = 1 / norm;
        continue;
      }
      // cosh t = 1 + mu / 2  <=>  sinh(t / 2) = sqrt(mu) / 2 (accurate for small mu).
      const double t = 2 * std::asinh(0.5 * std::sqrt(mu_[m]));
      theta_[m] = t;
      scale_[m] = 1 / (norm * 2 * std::sinh(t) * -std::expm1(-2.0 * n_line_ * t));
    }
  }
  const long stride = 2L * n_line_ + 1;
  if (stride * modes <= max_table_entries) {
    exp_.resize(static_cast<size_t>(stride * modes));
    for (int m = 0; m < modes; ++m) {
      for (long d = 0; d < stride; ++d) exp_[d * modes + m] = std::exp(-theta_[m] * d);
    }
  }
}

LatticeBoxGreen::Modes LatticeBoxGreen::Transform(const StencilTerms& stencil) const {
  Modes out;
  const int modes = num_modes();
  for (const auto& [cell, w] : stencil) {
    if (cell < 0 || cell >= grid_.num_cells()) {
      throw InputError(fmt::format("LatticeBoxGreen: stencil cell {} outside the {}x{}x{} grid",
                                   cell, grid_.nx, grid_.ny, grid_.nz));
    }
    const auto ijk = grid_.CellIjk(cell);
    const int li = ijk[line_];
    int l = 0;
    while (l < out.num_lines && out.line_index[l] != li) ++l;
    if (l == out.num_lines) {
      if (out.num_lines == 2) {
        throw InputError(
            "LatticeBoxGreen: a stencil spans more than two cells along the line axis (only"
            " trilinear electrode stencils are supported)");
      }
      out.line_index[out.num_lines++] = li;
      out.q.resize(static_cast<size_t>(out.num_lines) * modes, 0.0);
    }
    double* q = out.q.data() + static_cast<size_t>(l) * modes;
    const int ib = ijk[b_], ic = ijk[c_];
    for (int kc = 0; kc < nc_; ++kc) {
      const double wc = w * cos_c_[static_cast<size_t>(kc) * nc_ + ic];
      for (int kb = 0; kb < nb_; ++kb)
        q[kb + nb_ * kc] += wc * cos_b_[static_cast<size_t>(kb) * nb_ + ib];
    }
  }
  return out;
}

double LatticeBoxGreen::LineGreen(int m, int i, int s) const {
  const double n = n_line_;
  if (m == 0) {
    // Pseudo-inverse of the 1D Neumann Laplacian (zero mean; see the header).
    const double x = i + 0.5, y = s + 0.5;
    return scale_[0] * (-std::max(x, y) + (x * x + y * y) / (2 * n) + n / 3 - 1 / (12 * n));
  }
  // cosh(t (min + 1/2)) cosh(t (n - max - 1/2)) / (sinh t sinh(n t)) in decaying exponentials.
  const int d = std::abs(i - s), n2 = 2 * n_line_;
  const double t = theta_[m];
  return scale_[m] * (std::exp(-t * d) + std::exp(-t * (i + s + 1)) +
                      std::exp(-t * (n2 - i - s - 1)) + std::exp(-t * (n2 - d)));
}

double LatticeBoxGreen::Coupling(const Modes& a, const Modes& b) const {
  const int modes = num_modes();
  double sum = 0;
  for (int la = 0; la < a.num_lines; ++la) {
    const double* qa = a.q.data() + static_cast<size_t>(la) * modes;
    for (int lb = 0; lb < b.num_lines; ++lb) {
      const double* qb = b.q.data() + static_cast<size_t>(lb) * modes;
      const int i = a.line_index[la], s = b.line_index[lb];
      sum += qa[0] * qb[0] * LineGreen(0, i, s);
      if (exp_.empty()) {
        for (int m = 1; m < modes; ++m) sum += qa[m] * qb[m] * LineGreen(m, i, s);
        continue;
      }
      // The four exponentials of LineGreen from the table rows d = |i - s|, i + s + 1, ...
      const int d = std::abs(i - s), n2 = 2 * n_line_;
      const double* e0 = exp_.data() + static_cast<size_t>(d) * modes;
      const double* e1 = exp_.data() + static_cast<size_t>(i + s + 1) * modes;
      const double* e2 = exp_.data() + static_cast<size_t>(n2 - i - s - 1) * modes;
      const double* e3 = exp_.data() + static_cast<size_t>(n2 - d) * modes;
      for (int m = 1; m < modes; ++m) {
        sum += qa[m] * qb[m] * scale_[m] * (e0[m] + e1[m] + e2[m] + e3[m]);
      }
    }
  }
  return sum / conductance_;
}

double LatticeBoxGreen::Transfer(const Modes& e_plus,
                                 const Modes& e_minus,
                                 const Modes& r_plus,
                                 const Modes& r_minus) const {
  return Coupling(r_plus, e_plus) - Coupling(r_plus, e_minus) - Coupling(r_minus, e_plus) +
         Coupling(r_minus, e_minus);
}

}  // namespace shoal::field
