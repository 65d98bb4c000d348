#include "oscillators/status.h"

namespace shoal::osc {

std::string_view ToString(RunStatus status) {
  return status == RunStatus::kOk ? "ok" : "diverged";
}

}  // namespace shoal::osc
