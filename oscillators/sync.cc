#include "oscillators/sync.h"

#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"

namespace shoal::osc {

void SyncOptions::Validate(std::string_view where) const {
  internal::CheckNonNegative(where, "tolerance", tolerance);
  internal::CheckIntRange(where, "cluster_window", cluster_window, 1, INT64_MAX);
}

SyncResult AnalyzeSync(const Eigen::MatrixXd& trajectory, const SyncOptions& options) {
  options.Validate();
  if (trajectory.rows() < 1 || trajectory.cols() < 1) {
    internal::Fail("sync", "trajectory", "empty", "at least one row and one column");
  }
  const Eigen::Index rows = trajectory.rows();
  const Eigen::Index m = trajectory.cols();
  SyncResult r;
  // The largest pairwise distance at a step is max - min over devices; scan back from the end.
  Eigen::Index first = rows;
  for (Eigen::Index n = rows - 1; n >= 0; --n) {
    const double spread = trajectory.row(n).maxCoeff() - trajectory.row(n).minCoeff();
    if (!(spread <= options.tolerance)) break;
    first = n;
  }
  r.synchronised = first < rows;
  r.sync_step = r.synchronised ? first : -1;
  // Clusters: greedy by first member over the final window.
  const Eigen::Index w = std::min<Eigen::Index>(options.cluster_window, rows);
  const Eigen::MatrixXd tail = trajectory.bottomRows(w);
  r.cluster = Eigen::VectorXi::Constant(m, -1);
  for (Eigen::Index i = 0; i < m; ++i) {
    if (r.cluster[i] >= 0) continue;
    r.cluster[i] = r.num_clusters;
    for (Eigen::Index j = i + 1; j < m; ++j) {
      if (r.cluster[j] < 0 && (tail.col(i) - tail.col(j)).cwiseAbs().maxCoeff() <= options.tolerance) {
        r.cluster[j] = r.num_clusters;
      }
    }
    ++r.num_clusters;
  }
  return r;
}

}  // namespace shoal::osc
