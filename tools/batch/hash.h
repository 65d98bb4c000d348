#pragma once
/// Stable content hash for run identity: FNV-1a 64 (Fowler, Noll, Vo). The same bytes give the
/// same hash on every machine and in every build, so a manifest written on one node is valid
/// on another.

#include <cstdint>
#include <string>
#include <string_view>

namespace shoal::batch {

/// FNV-1a 64-bit hash of `bytes` (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
uint64_t Fnv1a64(std::string_view bytes);

/// `hash` as 16 lower-case hex digits.
std::string HexDigest(uint64_t hash);

}  // namespace shoal::batch
