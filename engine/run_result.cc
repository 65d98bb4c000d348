#include "engine/run_result.h"

namespace shoal::engine {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kComplete: return "complete";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kFailed: return "failed";
  }
  return "?";
}

}  // namespace shoal::engine
