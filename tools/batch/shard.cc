#include "tools/batch/shard.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdlib>

#include "common/error.h"

namespace shoal::batch {
namespace {

std::optional<long> ParseLong(const std::string& text) {
  long value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    return std::nullopt;
  }
  return value;
}

}  // namespace

std::string Shard::ToString() const { return fmt::format("{}/{}", k, n); }

std::optional<std::string> GetEnv(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (!value) return std::nullopt;
  return std::string(value);
}

Shard ParseShard(const std::string& text, const EnvLookup& env) {
  const SourceLocation where{"--shard", 0, 0};
  const size_t slash = text.find('/');
  if (slash == std::string::npos) {
    throw InputError(where, fmt::format("'{}': expected K/N (e.g. 0/4) or auto/N", text));
  }
  const std::string k_text = text.substr(0, slash);
  const auto n = ParseLong(text.substr(slash + 1));
  if (!n || *n < 1 || *n > 1000000) {
    throw InputError(where, fmt::format("'{}': N must be an integer in [1, 1000000]", text));
  }
  long k = 0;
  if (k_text == "auto") {
    const auto id_text = env("SLURM_ARRAY_TASK_ID");
    if (!id_text) {
      throw InputError(where, fmt::format("'{}': auto needs SLURM_ARRAY_TASK_ID (run inside a "
                                          "Slurm job array, or give K explicitly)",
                                          text));
    }
    const auto id = ParseLong(*id_text);
    if (!id)
      throw InputError(where,
                       fmt::format("SLURM_ARRAY_TASK_ID = '{}' is not an integer", *id_text));
    long min = 0;
    if (const auto min_text = env("SLURM_ARRAY_TASK_MIN")) {
      const auto parsed = ParseLong(*min_text);
      if (!parsed) {
        throw InputError(where,
                         fmt::format("SLURM_ARRAY_TASK_MIN = '{}' is not an integer", *min_text));
      }
      min = *parsed;
    }
    k = *id - min;
    if (k < 0 || k >= *n) {
      throw InputError(where, fmt::format("SLURM_ARRAY_TASK_ID = {} (minimum {}) gives shard {}, "
                                          "outside 0..{}; submit with --array={}-{}",
                                          *id, min, k, *n - 1, min, min + *n - 1));
    }
  } else {
    const auto parsed = ParseLong(k_text);
    if (!parsed || *parsed < 0 || *parsed >= *n) {
      throw InputError(
          where, fmt::format("'{}': K must be an integer in [0, {}] (or auto)", text, *n - 1));
    }
    k = *parsed;
  }
  return Shard{static_cast<int>(k), static_cast<int>(*n)};
}

}  // namespace shoal::batch
