#pragma once
/// Recomputation of the numeric claims of the paper's Sec. II ("Oscillators with Embodied
/// Coupling") and the hardware period-2 values of Sec. III, as a table of verdicts.
///
/// Each claim is recomputed with the oscillators/ library (maps, networks, second iterate,
/// delayed feedback, bifurcation sweeps) or, where the library has no such analysis, with
/// tools/paper_analysis.h. Nothing is forced to hold: where the paper is wrong or ambiguous
/// the verdict says so and `reading` states which model reading was used.
/// `shoal paper -o docs/` writes the table as docs/paper-claims.md and docs/paper-claims.json.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace shoal::tools {

/// Outcome of checking one claim.
enum class Verdict {
  kHolds,              ///< the recomputed value agrees with the paper
  kFails,              ///< it does not (the table says why)
  kHoldsUnderReading,  ///< agrees only under the stated model reading / definition
  kAmbiguous,          ///< the paper's statement admits readings with different outcomes
};

/// "holds" / "fails" / "holds only under a stated reading" / "ambiguous".
std::string_view ToString(Verdict verdict);

/// One row of the table.
struct PaperClaim {
  std::string id;           ///< stable key, e.g. "k2-period-doubling"
  std::string label;        ///< LaTeX label(s) of the equation/figure, e.g. "fig:BFe4"
  std::string claim;        ///< quote or close paraphrase of the paper
  std::string paper_value;  ///< the value the paper states ("" when qualitative)
  std::string shoal_value;  ///< what shoal computes (human-readable)
  Verdict verdict = Verdict::kAmbiguous;
  std::string reading;  ///< model reading / definitions used, and why the verdict
  std::string test;     ///< the test that backs the row, or why there is none
  /// Machine-readable computed values (also written to the JSON), e.g. {"k2_pd": -0.21005}.
  std::map<std::string, double> values;
};

/// Sizes of the numerical experiments behind the claims. The defaults are the paper's
/// (100 attempts per point, initial conditions in [0, 0.1]).
struct PaperClaimsOptions {
  int attempts = 100;          ///< random restarts per parameter value, >= 1
  int64_t coll_steps = 10000;  ///< steps per fig:Coll attempt (all transient but the last), >= 100
  int64_t transient = 5000;    ///< transient of the period classifications, >= 100
  uint64_t seed = 1;           ///< seed of every random draw (StreamSeed per item)
  /// Throws shoal::InputError "<where>.<field> = <value>; must be <range>".
  void Validate(std::string_view where = "paper") const;
};

/// Computes every claim (OpenMP inside; bitwise-identical results for any thread count).
/// Throws shoal::InputError on invalid options, shoal::NumericalError when an analysis fails.
std::vector<PaperClaim> ComputePaperClaims(const PaperClaimsOptions& options);

/// The table as a Markdown document (header, summary counts, one section per claim).
std::string PaperClaimsMarkdown(const std::vector<PaperClaim>& claims,
                                const PaperClaimsOptions& options);

/// The table as pretty-printed JSON: {"options": {...}, "claims": [{...}, ...]}.
std::string PaperClaimsJson(const std::vector<PaperClaim>& claims,
                            const PaperClaimsOptions& options);

}  // namespace shoal::tools
