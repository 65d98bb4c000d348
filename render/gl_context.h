#pragma once
/// An off-screen OpenGL 4.5 core-profile context, behind an abstract interface so that the
/// back end (OSMesa/llvmpipe today; EGL with a GPU later) can be replaced without touching
/// the renderers. The renderers draw into their own framebuffer objects, so the context's
/// default framebuffer is never used for output.

#include <memory>
#include <string>

namespace shoal::render {

/// A GL context that can be made current on the calling thread.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Makes the context current on this thread. Throws NumericalError when the driver refuses.
  virtual void MakeCurrent() = 0;
  /// Human-readable driver description, e.g. "OSMesa: llvmpipe (LLVM 15.0.6, 256 bits), 4.5".
  virtual std::string Description() const = 0;
};

/// Creates the default off-screen back end (OSMesa, GL 4.5 core profile) and makes it current.
/// Takes ~40 ms: create one per process (or per thread) and reuse it. Throws NumericalError
/// naming the requested version when the driver cannot provide it.
std::unique_ptr<GlContext> CreateOffscreenContext();

}  // namespace shoal::render
