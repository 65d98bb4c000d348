#pragma once
/// The rendering session: one off-screen GL context, the font atlas and the GPU resources
/// (shaders, buffers, colour-map textures, framebuffers) that every picture reuses. Create
/// one Renderer per thread and reuse it: creating the context costs ~40 ms, a field map ~10 ms.

#include <memory>
#include <string>

#include "render/font_atlas.h"

namespace shoal::render {

class GlContext;
namespace internal {
struct GpuState;
}

/// Options of a Renderer.
struct RendererOptions {
  std::string font_path = kDefaultFontPath;  ///< TrueType font for all text
  int samples = 4;  ///< MSAA samples per pixel (1 = no anti-aliasing; clamped to the driver's max)
};

/// Owns the GL context and everything that outlives one picture. Not thread-safe; the context
/// is current on the thread that created it.
class Renderer {
 public:
  /// Loads the font (InputError naming the Debian package when missing), then creates the
  /// context (NumericalError when OSMesa cannot give GL 4.5 core) and compiles the shaders.
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The font atlas used by all text.
  FontAtlas& font() { return *font_; }
  /// "OSMesa: llvmpipe (...), 4.5 (Core Profile) Mesa 22.3.6" etc.
  std::string Description() const;
  /// MSAA samples actually used.
  int samples() const;

 private:
  friend class Canvas;
  std::unique_ptr<FontAtlas> font_;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<internal::GpuState> gpu_;
};

}  // namespace shoal::render
