#pragma once
// GPU resources shared by all canvases of one Renderer (internal to render/).
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdint>
#include <string>

namespace shoal::render::internal {

struct GpuState {
  GLuint vao = 0, vbo = 0;            // 2D batches: x, y, u, v, r, g, b, a
  GLuint mesh_vao = 0, mesh_vbo = 0;  // 3D meshes: x, y, z, nx, ny, nz, r, g, b, a
  GLuint prog_solid = 0, prog_text = 0, prog_field = 0, prog_mesh = 0;
  GLuint atlas_tex = 0;
  uint64_t atlas_generation = ~uint64_t{0};
  GLuint cmap_tex[2] = {0, 0};  // indexed by ColormapKind
  GLuint data_tex = 0;
  GLuint mask_tex = 0;  // R8 coverage images (Canvas::AlphaImage)
  GLuint fbo_ms = 0, tex_color_ms = 0, rb_depth_ms = 0;  // colour: multisample texture
  GLuint prog_resolve = 0;  // averages the samples (faster than llvmpipe's resolve blit)
  GLuint fbo_resolve = 0, rb_color = 0;
  int target_w = 0, target_h = 0;
  int samples = 1;

  // Compiles the shaders and creates buffers and colour-map textures (context current).
  void Init(int requested_samples);
  // (Re)allocates the framebuffers for a width x height picture.
  void EnsureTargets(int w, int h);
  void Destroy();
};

// Throws NumericalError naming `where` when glGetError reports an error.
void CheckGl(const char* where);

}  // namespace shoal::render::internal
