#define LANE_KERNEL_NS baseline
#include "oscillators/internal/lane_kernel_impl.h"

namespace shoal::osc::internal {

void RunLanesBaseline(MapKind map, bool self, bool delay, bool coupled, Lanes& lanes,
                      const LaneRecord& rec) {
  baseline::RunAll(map, self, delay, coupled, lanes, rec);
}

void RunLanes(MapKind map, bool self, bool delay, bool coupled, Lanes& lanes,
              const LaneRecord& rec) {
#if defined(__x86_64__) && defined(SHOAL_OSC_HAVE_AVX2_KERNEL)
  if (__builtin_cpu_supports("avx2")) return RunLanesAvx2(map, self, delay, coupled, lanes, rec);
#endif
  RunLanesBaseline(map, self, delay, coupled, lanes, rec);
}

}  // namespace shoal::osc::internal
