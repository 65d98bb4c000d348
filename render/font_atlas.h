#pragma once
/// Glyphs rasterised by FreeType into one 8-bit atlas (the texture the canvas draws text
/// from). Glyphs are added on first use, so any Unicode character of the font works.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace shoal::render {

/// The font shoal uses unless told otherwise (Debian package fonts-dejavu-core).
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Horizontal extent of a laid-out string [px]: advance width, and ascent/descent above/below
/// the baseline of the font at that size.
struct TextExtent {
  double width = 0;
  double ascent = 0;
  double descent = 0;
};

/// A FreeType face plus a glyph atlas (kAtlasSize^2 pixels, one byte coverage each).
class FontAtlas {
 public:
  static constexpr int kAtlasSize = 1024;

  /// One rasterised glyph: its place in the atlas and its metrics [px].
  struct Glyph {
    int x = 0, y = 0, w = 0, h = 0;  ///< atlas rectangle (top-left origin)
    int left = 0, top = 0;           ///< bitmap offset from the pen: right, up
    double advance = 0;              ///< pen advance
  };

  /// Loads the font file. Throws InputError naming the path (and the Debian package
  /// fonts-dejavu-core) when it is missing or FreeType cannot read it.
  explicit FontAtlas(const std::string& font_path = kDefaultFontPath);
  ~FontAtlas();
  FontAtlas(const FontAtlas&) = delete;
  FontAtlas& operator=(const FontAtlas&) = delete;

  /// The glyph of code point `cp` at `pixel_size` (6..200), rasterising it on first use.
  /// Characters the font lacks give its "missing glyph" box. Throws NumericalError when the
  /// atlas is full.
  const Glyph& Get(char32_t cp, int pixel_size);
  /// Extent of a UTF-8 string at `pixel_size`.
  TextExtent Measure(std::string_view utf8, int pixel_size);
  /// Ascent and descent of the font at `pixel_size` [px] (for line layout).
  TextExtent LineMetrics(int pixel_size);

  /// Atlas pixels (kAtlasSize x kAtlasSize, row-major, top row first).
  const std::vector<uint8_t>& pixels() const { return pixels_; }
  /// Incremented whenever a glyph is added (the canvas re-uploads the texture on change).
  uint64_t generation() const { return generation_; }
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::vector<uint8_t> pixels_;
  std::unordered_map<uint64_t, Glyph> glyphs_;
  int shelf_x_ = 1, shelf_y_ = 1, shelf_h_ = 0;  // shelf packer state
  uint64_t generation_ = 0;
};

/// Decodes UTF-8 to code points (invalid bytes become U+FFFD).
std::u32string DecodeUtf8(std::string_view utf8);

}  // namespace shoal::render
