// OSMesa back end of GlContext. libOSMesa exports the GL entry points itself, so nothing here
// (or anywhere in shoal) links libGL; OSMesa types stay inside this file.
#include <GL/osmesa.h>
#include <GL/gl.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "render/gl_context.h"

namespace shoal::render {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (ctx_ == nullptr) {
      throw NumericalError(
          "OSMesa could not create an OpenGL 4.5 core-profile context; shoal needs Mesa >= 20 "
          "with llvmpipe (Debian package libosmesa6). Check LIBGL_ALWAYS_SOFTWARE / "
          "GALLIUM_DRIVER are not forcing softpipe.");
    }
    // The default framebuffer is a 1x1 dummy: renderers draw into their own FBOs.
    buffer_.assign(4, 0);
    MakeCurrent();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }

  void MakeCurrent() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw NumericalError("OSMesaMakeCurrent failed");
    }
  }

  std::string Description() const override {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string("OSMesa: ") + (renderer ? renderer : "?") + ", " + (version ? version : "?");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> CreateOffscreenContext() { return std::make_unique<OsMesaContext>(); }

}  // namespace shoal::render
