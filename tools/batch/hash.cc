#include "tools/batch/hash.h"

#include <fmt/format.h>

namespace shoal::batch {

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    hash ^= static_cast<uint8_t>(c);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::string HexDigest(uint64_t hash) { return fmt::format("{:016x}", hash); }

}  // namespace shoal::batch
