#include "oscillators/map.h"

#include "common/error.h"
#include "oscillators/internal/enum_names.h"

namespace shoal::osc {

std::string_view ToString(MapKind kind) {
  switch (kind) {
    case MapKind::kTransformed:
      return "transformed";
    case MapKind::kLogistic:
      return "logistic";
    case MapKind::kStrayAlpha:
      return "stray-alpha";
  }
  return "?";
}

MapKind ParseMapKind(std::string_view name) {
  static constexpr MapKind kAll[] = {MapKind::kTransformed, MapKind::kLogistic,
                                     MapKind::kStrayAlpha};
  return internal::ParseEnum("map", name, kAll, &ToString);
}

double ConjugacyShift(double alpha) {
  if (alpha == 0.0) throw InputError("alpha = 0; the conjugacy shift (alpha-1)/alpha needs alpha != 0");
  return (alpha - 1.0) / alpha;
}
double TransformedToLogistic(double alpha, double x) { return x + ConjugacyShift(alpha); }
double LogisticToTransformed(double alpha, double y) { return y - ConjugacyShift(alpha); }

}  // namespace shoal::osc
