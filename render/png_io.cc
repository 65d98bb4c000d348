#include "render/png_io.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/version.h"

namespace shoal::render {
namespace {

// libpng reports errors by longjmp; the handler keeps libpng's message for our exception.
struct PngErrorState {
  char message[256] = {0};
};

void OnPngError(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", msg);
  png_longjmp(png, 1);
}
void OnPngWarning(png_structp, png_const_charp) {}

struct WriteSink {
  std::string* out;
};
void WriteToString(png_structp png, png_bytep data, png_size_t n) {
  auto* sink = static_cast<WriteSink*>(png_get_io_ptr(png));
  sink->out->append(reinterpret_cast<const char*>(data), n);
}
void FlushNothing(png_structp) {}

struct ReadSource {
  const unsigned char* data;
  size_t size;
  size_t pos;
};
void ReadFromBuffer(png_structp png, png_bytep out, png_size_t n) {
  auto* src = static_cast<ReadSource*>(png_get_io_ptr(png));
  if (src->pos + n > src->size) png_error(png, "truncated PNG data");
  std::memcpy(out, src->data + src->pos, n);
  src->pos += n;
}

bool IsOpaque(const Image& image) {
  for (size_t i = 3; i < image.pixels.size(); i += 4) {
    if (image.pixels[i] != 255) return false;
  }
  return true;
}

// The encoder proper; all C++ objects it touches are owned by the caller so that longjmp
// skips no destructor. Returns false on a libpng error (message in `err`).
bool EncodeRaw(const Image& image, const std::vector<png_text>& texts, int level, bool opaque,
               const std::vector<png_bytep>& rows, WriteSink* sink, PngErrorState* err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, sink, WriteToString, FlushNothing);
  png_set_compression_level(png, level);
  // The "up" filter suits smooth field maps and is much faster than adaptive filtering.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8,
               opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  if (!texts.empty()) {
    png_set_text(png, info, texts.data(), static_cast<int>(texts.size()));
  }
  png_write_info(png, info);
  if (opaque) png_set_filler(png, 0, PNG_FILLER_AFTER);  // drop alpha: RGBA rows in, RGB out
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool DecodeRaw(ReadSource* src, Image* image, PngMetadata* meta, PngErrorState* err,
               std::vector<png_bytep>* rows) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, err, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, src, ReadFromBuffer);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  image->width = static_cast<int>(png_get_image_width(png, info));
  image->height = static_cast<int>(png_get_image_height(png, info));
  image->pixels.assign(static_cast<size_t>(image->width) * static_cast<size_t>(image->height) * 4,
                       0);
  rows->resize(static_cast<size_t>(image->height));
  for (int y = 0; y < image->height; ++y) {
    (*rows)[static_cast<size_t>(y)] =
        image->pixels.data() + static_cast<size_t>(y) * static_cast<size_t>(image->width) * 4;
  }
  png_read_image(png, rows->data());
  png_read_end(png, info);
  png_textp text = nullptr;
  int num_text = 0;
  png_get_text(png, info, &text, &num_text);
  for (int i = 0; i < num_text; ++i) (*meta)[text[i].key] = text[i].text;
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

PngMetadata MakePngMetadata(std::string_view scene, double time, std::string_view quantity) {
  PngMetadata m;
  if (!scene.empty()) m["scene"] = std::string(scene);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g s", time);
  m["time"] = buf;
  if (!quantity.empty()) m["quantity"] = std::string(quantity);
  m["shoal-version"] = kVersion;
  return m;
}

std::string EncodePng(const Image& image, const PngMetadata& metadata,
                      const PngEncodeOptions& options) {
  if (options.compression_level < 0 || options.compression_level > 9) {
    throw InputError("PNG compression_level = " + std::to_string(options.compression_level) +
                     "; must be in [0, 9]");
  }
  SHOAL_CHECK(image.width > 0 && image.height > 0 &&
              image.pixels.size() == static_cast<size_t>(image.width) *
                                         static_cast<size_t>(image.height) * 4)
      << "malformed image " << image.width << "x" << image.height;
  std::vector<std::string> keys, values;
  for (const auto& [k, v] : metadata) {
    if (k.empty() || k.size() > 79) {
      throw InputError("PNG metadata keyword '" + k + "': must be 1-79 characters");
    }
    keys.push_back(k);
    values.push_back(v);
  }
  std::vector<png_text> texts(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    std::memset(&texts[i], 0, sizeof(png_text));
    texts[i].compression = PNG_TEXT_COMPRESSION_NONE;
    texts[i].key = keys[i].data();
    texts[i].text = values[i].data();
    texts[i].text_length = values[i].size();
  }
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<size_t>(y)] = const_cast<png_bytep>(
        image.pixels.data() + static_cast<size_t>(y) * static_cast<size_t>(image.width) * 4);
  }
  std::string out;
  out.reserve(image.pixels.size() / 4);
  WriteSink sink{&out};
  PngErrorState err;
  if (!EncodeRaw(image, texts, options.compression_level, IsOpaque(image), rows, &sink, &err)) {
    throw InputError(std::string("PNG encoding failed: ") + err.message);
  }
  return out;
}

DecodedPng DecodePng(std::string_view bytes) {
  if (bytes.size() < 8 ||
      png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    throw InputError("not a PNG (bad signature)");
  }
  DecodedPng result;
  ReadSource src{reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), 0};
  PngErrorState err;
  std::vector<png_bytep> rows;
  if (!DecodeRaw(&src, &result.image, &result.metadata, &err, &rows)) {
    throw InputError(std::string("PNG decoding failed: ") + err.message);
  }
  return result;
}

DecodedPng ReadPng(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open PNG for reading");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return DecodePng(bytes);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

void WritePng(const std::filesystem::path& path, const Image& image, const PngMetadata& metadata,
              const PngEncodeOptions& options) {
  WriteFileAtomic(path, EncodePng(image, metadata, options));
}

}  // namespace shoal::render
