#include "render/plot_common.h"

#include "common/error.h"

namespace shoal::render {

void ValidatePlotFrame(const PlotFrameOptions& o) {
  if (o.width < 300 || o.height < 200 || o.width > 8192 || o.height > 8192) {
    throw InputError("plot size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " px: need 300x200 to 8192x8192");
  }
}

}  // namespace shoal::render
