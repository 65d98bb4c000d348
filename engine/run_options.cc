#include "engine/run_options.h"

#include <string>

#include "common/error.h"

namespace shoal::engine {

CouplingModel ParseCouplingModel(std::string_view name, std::string_view where) {
  if (auto m = ParseEnum<CouplingModel>(name)) return *m;
  throw InputError(std::string(where) + ": coupling = '" + std::string(name) +
                   "'; allowed: hardware, matrix, per-dipole");
}

PerDipoleReduction ParsePerDipoleReduction(std::string_view name, std::string_view where) {
  if (auto r = ParseEnum<PerDipoleReduction>(name)) return *r;
  throw InputError(std::string(where) + ": per-dipole reduction = '" + std::string(name) +
                   "'; allowed: mean, max");
}

}  // namespace shoal::engine
