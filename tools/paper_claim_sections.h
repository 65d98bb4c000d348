#pragma once
/// The sections of `shoal paper`'s claim table (implementation detail of paper_claims.cc):
/// each function recomputes the claims of one part of the paper's Sec. II and returns rows in
/// paper order. Exposed in a header so tests can call single sections.

#include <vector>

#include "tools/paper_claims.h"

namespace shoal::tools {

/// Logistic / transformed map: stationary states, stability regions, conjugacy, period-2
/// values at alpha = 3.1 (incl. the hardware values of Sec. III), fig:TeorDesynch extremes.
std::vector<PaperClaim> MapClaims(const PaperClaimsOptions& options);

/// m = 2 coupled system (Sec. II-B): 16 stationary states of eq:couplSecond, the k2
/// bifurcations at -0.21 / +0.33 and their types, fig:BFe4 scenarios, fig:BFe3 multistability.
std::vector<PaperClaim> CoupledPairClaims(const PaperClaimsOptions& options);

/// m > 2 networks: fig:Coll1 (ratio vs m), fig:Coll2 (ratio vs e), fig:CollMirror (period and
/// synchronisation with and without the electrical mirror).
std::vector<PaperClaim> CollectiveClaims(const PaperClaimsOptions& options);

/// Delayed feedback (Sec. II-C): stationary-state formula, Jacobian, fig:BFDelay shifts,
/// fig:BFDelayK2 ranges of k3 and k4, fig:EigDel.
std::vector<PaperClaim> DelayedClaims(const PaperClaimsOptions& options);

}  // namespace shoal::tools
