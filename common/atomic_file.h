#pragma once
/// Atomic output files: write to a temporary file in the same directory, flush, then rename
/// over the target, so that an interrupted run never leaves a half-written file that looks
/// complete.

#include <filesystem>
#include <string>
#include <string_view>

namespace shoal {

/// Writes `contents` to `path` atomically (temp file + fsync + rename). Creates missing parent
/// directories. Throws InputError naming the path when it cannot be written.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

}  // namespace shoal
