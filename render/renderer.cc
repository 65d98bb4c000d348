#include "render/renderer.h"

#include "render/gl_context.h"
#include "render/internal/gpu_state.h"

namespace shoal::render {

Renderer::Renderer(const RendererOptions& options)
    : font_(std::make_unique<FontAtlas>(options.font_path)),
      context_(CreateOffscreenContext()),
      gpu_(std::make_unique<internal::GpuState>()) {
  gpu_->Init(options.samples);
}

Renderer::~Renderer() {
  context_->MakeCurrent();
  gpu_->Destroy();
}

std::string Renderer::Description() const { return context_->Description(); }

int Renderer::samples() const { return gpu_->samples; }

}  // namespace shoal::render
