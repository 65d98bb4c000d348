#pragma once
/// shoal's version string (from CMake's project version).
namespace shoal {
inline constexpr const char* kVersion = SHOAL_VERSION;
}  // namespace shoal
