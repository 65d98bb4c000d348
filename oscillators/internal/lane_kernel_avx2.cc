// Built with -mavx2 (no -mfma: every product and sum rounds as in the baseline build).
#define LANE_KERNEL_NS avx2
#include "oscillators/internal/lane_kernel_impl.h"

namespace shoal::osc::internal {

void RunLanesAvx2(MapKind map, bool self, bool delay, bool coupled, Lanes& lanes,
                  const LaneRecord& rec) {
  avx2::RunAll(map, self, delay, coupled, lanes, rec);
}

}  // namespace shoal::osc::internal
