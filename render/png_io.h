#pragma once
/// PNG encoding and decoding (libpng) with tEXt metadata, and atomic PNG output.

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "render/image.h"

namespace shoal::render {

/// tEXt chunks written into a PNG: keyword -> text (keywords 1-79 Latin-1 characters).
/// shoal writes "scene", "time", "quantity" and "shoal-version" (see MakePngMetadata).
using PngMetadata = std::map<std::string, std::string>;

/// Standard metadata of a shoal picture: scene name, simulation time [s] (printed with %.6g),
/// quantity name, and "shoal-version" = shoal::kVersion. Empty scene/quantity are left out.
PngMetadata MakePngMetadata(std::string_view scene, double time, std::string_view quantity);

/// Options of the PNG encoder.
struct PngEncodeOptions {
  /// zlib level 0..9, always with the "up" row filter (smooth maps compress well with it).
  /// Level 1 (default) encodes a 1024x768 map in ~12 ms, 4x faster than zlib's default 6, for
  /// ~25 % larger files; use 9 for files that go into a repository.
  int compression_level = 1;
};

/// Encodes `image` (RGB if fully opaque, else RGBA) with the given tEXt chunks into PNG bytes.
/// Deterministic: the same image and metadata give the same bytes. Throws InputError for a bad
/// keyword or compression level.
std::string EncodePng(const Image& image, const PngMetadata& metadata = {},
                      const PngEncodeOptions& options = {});

/// A decoded PNG: the image (always expanded to RGBA8) and its tEXt chunks.
struct DecodedPng {
  Image image;
  PngMetadata metadata;
};

/// Decodes PNG bytes (any bit depth / colour type libpng reads). Throws InputError when the bytes
/// are not a PNG.
DecodedPng DecodePng(std::string_view bytes);

/// Reads and decodes a PNG file. Throws InputError naming the path when it cannot be read.
DecodedPng ReadPng(const std::filesystem::path& path);

/// Encodes and writes `image` to `path` atomically (WriteFileAtomic). Throws InputError naming
/// the path when it cannot be written.
void WritePng(const std::filesystem::path& path, const Image& image,
              const PngMetadata& metadata = {}, const PngEncodeOptions& options = {});

}  // namespace shoal::render
