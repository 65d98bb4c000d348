#pragma once
/// Synchronisation of a network trajectory: time to synchronise and number of clusters.

#include <cstdint>
#include <string_view>

#include <Eigen/Core>

namespace shoal::osc {

/// Options of the synchronisation analysis.
struct SyncOptions {
  /// Two devices agree at step n when |x^i_n - x^j_n| <= tolerance. 1e-6 is far below the
  /// O(0.1) period-2 amplitudes and far above rounding.
  double tolerance = 1e-6;
  int64_t cluster_window = 16;  ///< final rows over which cluster membership is judged (>= 1)
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "sync") const;
};

/// Result of AnalyzeSync.
struct SyncResult {
  bool synchronised = false;  ///< all devices agree from sync_step to the last row
  int64_t sync_step = -1;     ///< first row n from which max_ij |x^i - x^j| <= tol holds; -1 if never
  int num_clusters = 0;       ///< groups of devices agreeing over the final cluster_window rows
  Eigen::VectorXi cluster;    ///< cluster index of each device (0-based, by first member)
};

/// Analyses `trajectory` (rows = steps, columns = devices; at least one row).
/// Throws shoal::InputError on an empty trajectory or invalid options.
SyncResult AnalyzeSync(const Eigen::MatrixXd& trajectory, const SyncOptions& options = {});

}  // namespace shoal::osc
