#pragma once
/// The number of other devices from the total coupling (the `neighbours` quantity), given
/// the gain one neighbour contributes (paper Sec. II-B, fig:Coll1: "the number of devices ...
/// can be measured"; with the distances fixed, or known on average, m follows from G).
///
///   n = G_i / g_1,   count = round(n) (>= 0),
/// with g_1 the per-neighbour gain (e.g. the mean g_ij at the group's spacing, or e - s/2 of
/// eq:couplingTermRandom). Its standard error combines the estimate's and the spread of the
/// individual gains about g_1 (relative spread r per neighbour adds r sqrt(n) devices):
///   se(n)^2 = (se(G)/g_1)^2 + r^2 n.
/// Jointly (without g_1) the count comes from the desynchronisation beats (beat_analyzer.h).

namespace shoal::osc::perception {

struct NeighbourEstimate {
  bool valid = false;
  double value = 0.0;      ///< n = G / g_1 (real)
  int count = 0;           ///< round(n), >= 0
  double std_error = 0.0;  ///< se(n) (see file comment)
};

/// n from G (with its standard error), the per-neighbour gain g_1 (non-zero) and the
/// relative spread of the individual gains about it (>= 0). Invalid for non-finite input or
/// g_1 == 0.
NeighbourEstimate NeighboursFromCouplingSum(double coupling_sum,
                                            double coupling_std_error,
                                            double gain_per_neighbour,
                                            double relative_spread);

}  // namespace shoal::osc::perception
