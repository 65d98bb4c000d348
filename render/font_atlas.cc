#include "render/font_atlas.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.h"

namespace shoal::render {

struct FontAtlas::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  int current_size = 0;
  ~Impl() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
  void SetSize(int px) {
    if (px != current_size) {
      FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
      current_size = px;
    }
  }
};

FontAtlas::FontAtlas(const std::string& font_path) : impl_(std::make_unique<Impl>()), path_(font_path) {
  if (!std::filesystem::exists(font_path)) {
    throw InputError("font '" + font_path +
                     "' not found; install the Debian package fonts-dejavu-core "
                     "(apt-get install fonts-dejavu-core) or pass another TrueType font");
  }
  if (FT_Init_FreeType(&impl_->library) != 0) {
    throw NumericalError("FreeType initialisation failed");
  }
  if (FT_New_Face(impl_->library, font_path.c_str(), 0, &impl_->face) != 0) {
    throw InputError("font '" + font_path +
                     "': FreeType cannot read it as a font; use DejaVuSans.ttf from the Debian "
                     "package fonts-dejavu-core");
  }
  pixels_.assign(static_cast<size_t>(kAtlasSize) * kAtlasSize, 0);
}

FontAtlas::~FontAtlas() = default;

const FontAtlas::Glyph& FontAtlas::Get(char32_t cp, int px) {
  SHOAL_CHECK(px >= 6 && px <= 200) << "font pixel size " << px;
  const uint64_t key = (static_cast<uint64_t>(px) << 32) | static_cast<uint64_t>(cp);
  auto it = glyphs_.find(key);
  if (it != glyphs_.end()) return it->second;
  impl_->SetSize(px);
  FT_Face face = impl_->face;
  const FT_UInt index = FT_Get_Char_Index(face, cp);
  if (FT_Load_Glyph(face, index, FT_LOAD_DEFAULT) != 0 ||
      FT_Render_Glyph(face->glyph, FT_RENDER_MODE_NORMAL) != 0) {
    throw NumericalError("FreeType failed to render code point " + std::to_string(static_cast<uint32_t>(cp)));
  }
  const FT_Bitmap& bm = face->glyph->bitmap;
  Glyph g;
  g.w = static_cast<int>(bm.width);
  g.h = static_cast<int>(bm.rows);
  g.left = face->glyph->bitmap_left;
  g.top = face->glyph->bitmap_top;
  g.advance = face->glyph->advance.x / 64.0;
  // Shelf packing with a 1-pixel gutter.
  if (shelf_x_ + g.w + 1 > kAtlasSize) {
    shelf_x_ = 1;
    shelf_y_ += shelf_h_ + 1;
    shelf_h_ = 0;
  }
  if (shelf_y_ + g.h + 1 > kAtlasSize) {
    throw NumericalError("glyph atlas full (" + std::to_string(glyphs_.size()) +
                         " glyphs); use fewer font sizes");
  }
  g.x = shelf_x_;
  g.y = shelf_y_;
  for (int r = 0; r < g.h; ++r) {
    for (int c = 0; c < g.w; ++c) {
      pixels_[static_cast<size_t>(g.y + r) * kAtlasSize + static_cast<size_t>(g.x + c)] =
          bm.buffer[r * bm.pitch + c];
    }
  }
  shelf_x_ += g.w + 1;
  shelf_h_ = std::max(shelf_h_, g.h);
  ++generation_;
  return glyphs_.emplace(key, g).first->second;
}

TextExtent FontAtlas::LineMetrics(int px) {
  impl_->SetSize(px);
  const FT_Size_Metrics& m = impl_->face->size->metrics;
  return {0.0, m.ascender / 64.0, -m.descender / 64.0};
}

TextExtent FontAtlas::Measure(std::string_view utf8, int px) {
  TextExtent e = LineMetrics(px);
  for (char32_t cp : DecodeUtf8(utf8)) e.width += Get(cp, px).advance;
  return e;
}

std::u32string DecodeUtf8(std::string_view s) {
  std::u32string out;
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + static_cast<size_t>(len) > s.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = len == 1 ? c : len == 2 ? (c & 0x1F) : len == 3 ? (c & 0x0F) : (c & 0x07);
    bool ok = true;
    for (int k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + static_cast<size_t>(k)]);
      if ((cc >> 6) != 2) ok = false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    out.push_back(ok ? cp : 0xFFFD);
    i += ok ? static_cast<size_t>(len) : 1;
  }
  return out;
}

}  // namespace shoal::render
