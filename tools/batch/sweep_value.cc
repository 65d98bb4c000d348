#include "tools/batch/sweep_value.h"

#include <charconv>
#include <system_error>

#include "common/error.h"

namespace shoal::batch {

std::string FormatReal(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  SHOAL_CHECK(result.ec == std::errc()) << "to_chars failed for " << value;
  return std::string(buffer, result.ptr);
}

std::string FormatSweepValue(const SweepValue& value) {
  struct Visitor {
    std::string operator()(int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return FormatReal(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return v; }
  };
  return std::visit(Visitor{}, value);
}

}  // namespace shoal::batch
