#pragma once
/// The FaceSystem's operator as a dense matrix, assembled straight from face_system.h's
/// definition: the independent reference the solver tests compare CHOLMOD and PFMG against.
/// Faces touching an inactive cell are closed; inactive cells get identity rows (the solvers
/// return 0 V there for a zero right-hand side).

#include <Eigen/Core>

#include "field/face_system.h"

namespace shoal::field::testing {

inline Eigen::MatrixXd DenseOperator(const FaceSystem& s) {
  const int n = s.num_cells();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  auto couple = [&](int c, int d, double g) {
    if (!s.active[c] || !s.active[d]) return;
    a(c, c) += g;
    a(d, d) += g;
    a(c, d) -= g;
    a(d, c) -= g;
  };
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const int c = s.CellIndex(i, j, k);
        if (i > 0) couple(c, s.CellIndex(i - 1, j, k), s.gx[s.XFace(i, j, k)]);
        if (j > 0) couple(c, s.CellIndex(i, j - 1, k), s.gy[s.YFace(i, j, k)]);
        if (k > 0) couple(c, s.CellIndex(i, j, k - 1), s.gz[s.ZFace(i, j, k)]);
      }
  a(s.ground_cell, s.ground_cell) += s.ground_conductance;
  for (int c = 0; c < n; ++c)
    if (!s.active[c]) a(c, c) = 1.0;
  return a;
}

}  // namespace shoal::field::testing
