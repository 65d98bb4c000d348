// Exploration (temporary main; becomes the accuracy study).
#include <cstdio>
#include <string>

#include "tests/oscillators/perception/scenario.h"

using namespace shoal::testbed;
using shoal::osc::perception::PartnerTiming;

void Print(const char* label, const GroupScenario& s) {
  const GroupOutcome o = RunGroup(s);
  std::printf("%-28s max err %.4f mean %.4f ratio max %.4f |", label, o.max_error(), o.mean_error(),
              o.max_error_ratio());
  for (const auto& d : o.devices)
    std::printf(" %.4f/%.4f/%.4f(a%.3f,se%.1e)", d.truth, d.final_estimate, d.final_ratio_estimate,
                d.amplitude, d.final_std_error);
  std::printf("\n");
}

int main() {
  GroupScenario s;
  s.ideal_chain = true;
  s.equal_row_sums = true;
  Print("ideal equal", s);
  s.equal_row_sums = false;
  Print("ideal unequal", s);
  s.ideal_chain = false;
  s.equal_row_sums = true;
  s.noise = 0;
  Print("chain equal noise0", s);
  s.noise = 0.005;
  Print("chain equal noise5", s);
  s.equal_row_sums = false;
  Print("chain unequal noise5", s);
  for (double k2 : {0.1, 0.3, -0.3}) {
    for (double ph : {0.0, 0.05, 0.3, 1.0}) {
      s.k2 = k2;
      s.phase_spread = ph;
      char b[64];
      std::snprintf(b, sizeof b, "k2 %.1f phases %.2f", k2, ph);
      Print(b, s);
    }
  }
}
