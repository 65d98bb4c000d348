#include "field/linear_solver.h"

#include <fmt/format.h>

#include "common/error.h"

namespace shoal::field {

namespace {

// Throws InputError if a term of `v` lies outside the grid.
void CheckCells(const SparseCells& v, int num_cells, const char* what, size_t index) {
  for (const auto& [c, w] : v) {
    if (c < 0 || c >= num_cells) {
      throw InputError(
          fmt::format("SolveBilinear: {} {} has cell index {}, outside the grid of"
                      " {} cells",
                      what, index, c, num_cells));
    }
  }
}

}  // namespace

// Default: dense right-hand sides, one full Solve (warm-started from *fields), then read.
Eigen::MatrixXd LinearSolver::SolveBilinear(int num_cells,
                                            const std::vector<SparseCells>& sources,
                                            const std::vector<SparseCells>& readings,
                                            Eigen::MatrixXd* fields) {
  for (size_t s = 0; s < sources.size(); ++s) CheckCells(sources[s], num_cells, "source", s);
  for (size_t r = 0; r < readings.size(); ++r) CheckCells(readings[r], num_cells, "reading", r);
  const int ns = static_cast<int>(sources.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(readings.size()), ns);
  if (ns == 0) return out;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(num_cells, ns);
  for (int s = 0; s < ns; ++s) {
    for (const auto& [c, w] : sources[s]) b(c, s) += w;
  }
  Eigen::MatrixXd local;
  Eigen::MatrixXd* x = fields != nullptr ? fields : &local;
  Solve(b, x);
  for (size_t r = 0; r < readings.size(); ++r) {
    for (int s = 0; s < ns; ++s) {
      double v = 0;
      for (const auto& [c, w] : readings[r]) v += w * (*x)(c, s);
      out(static_cast<Eigen::Index>(r), s) = v;
    }
  }
  return out;
}

}  // namespace shoal::field
