#include "render/internal/gpu_state.h"

#include <algorithm>
#include <string>
#include <vector>

#include "common/error.h"
#include "render/colormap.h"

namespace shoal::render::internal {
namespace {

constexpr const char* kVs2d = R"(#version 450 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform vec2 u_size;
out vec2 v_uv;
out vec4 v_color;
void main() {
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, 1.0 - a_pos.y / u_size.y * 2.0, 0.0, 1.0);
  v_uv = a_uv;
  v_color = a_color;
})";

constexpr const char* kFsSolid = R"(#version 450 core
in vec2 v_uv;
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; })";

constexpr const char* kFsText = R"(#version 450 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 o_color;
void main() { o_color = vec4(v_color.rgb, v_color.a * texture(u_atlas, v_uv).r); })";

// Colour-mapped scalar image: R = colour-map position t, G = 1 where data exist.
constexpr const char* kFsField = R"(#version 450 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_data;
uniform sampler2D u_cmap;
uniform vec4 u_mask;
out vec4 o_color;
void main() {
  vec2 d = texture(u_data, v_uv).rg;
  if (d.g < 0.5) { o_color = u_mask; return; }
  float t = clamp(d.r, 0.0, 1.0);
  o_color = texture(u_cmap, vec2((t * 255.0 + 0.5) / 256.0, 0.5));
})";

constexpr const char* kVsMesh = R"(#version 450 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_normal_eye;
out vec3 v_pos_eye;
out vec4 v_color;
void main() {
  vec4 p = u_view * vec4(a_pos, 1.0);
  v_pos_eye = p.xyz;
  v_normal_eye = mat3(u_view) * a_normal;
  v_color = a_color;
  gl_Position = u_proj * p;
})";

constexpr const char* kFsMesh = R"(#version 450 core
in vec3 v_normal_eye;
in vec3 v_pos_eye;
in vec4 v_color;
uniform int u_lit;
uniform vec3 u_light;
out vec4 o_color;
void main() {
  if (u_lit == 0) { o_color = v_color; return; }
  vec3 n = normalize(v_normal_eye);
  vec3 l = normalize(u_light);
  vec3 v = normalize(-v_pos_eye);
  if (dot(n, v) < 0.0) n = -n;  // light the side facing the eye, whatever the winding
  vec3 h = normalize(l + v);
  float diffuse = max(dot(n, l), 0.0);
  float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.35;
  vec3 c = v_color.rgb * (0.28 + 0.72 * diffuse) + vec3(spec);
  o_color = vec4(min(c, vec3(1.0)), v_color.a);
})";

// Box-filter resolve of the multisampled colour texture: one full-screen triangle.
constexpr const char* kVsResolve = R"(#version 450 core
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
})";

constexpr const char* kFsResolve = R"(#version 450 core
uniform sampler2DMS u_ms;
uniform int u_samples;
out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (u_samples == 4) {  // the common case, unrolled
    o_color = 0.25 * (texelFetch(u_ms, p, 0) + texelFetch(u_ms, p, 1) + texelFetch(u_ms, p, 2) +
                      texelFetch(u_ms, p, 3));
    return;
  }
  vec4 sum = vec4(0.0);
  for (int i = 0; i < u_samples; ++i) sum += texelFetch(u_ms, p, i);
  o_color = sum / float(u_samples);
})";

GLuint Compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof(log), nullptr, log);
    throw NumericalError(std::string("GL shader compilation failed: ") + log);
  }
  return s;
}

GLuint Link(const char* vs, const char* fs) {
  const GLuint v = Compile(GL_VERTEX_SHADER, vs), f = Compile(GL_FRAGMENT_SHADER, fs);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof(log), nullptr, log);
    throw NumericalError(std::string("GL program link failed: ") + log);
  }
  glDeleteShader(v);
  glDeleteShader(f);
  return p;
}

}  // namespace

void CheckGl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    throw NumericalError(std::string("OpenGL error 0x") + std::to_string(e) + " in " + where);
  }
}

void GpuState::Init(int requested_samples) {
  prog_solid = Link(kVs2d, kFsSolid);
  prog_text = Link(kVs2d, kFsText);
  prog_field = Link(kVs2d, kFsField);
  prog_mesh = Link(kVsMesh, kFsMesh);
  prog_resolve = Link(kVsResolve, kFsResolve);

  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &vbo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  const GLsizei stride = 8 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(2 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(4 * sizeof(float)));

  glGenVertexArrays(1, &mesh_vao);
  glGenBuffers(1, &mesh_vbo);
  glBindVertexArray(mesh_vao);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo);
  const GLsizei mstride = 10 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, mstride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, mstride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, mstride, reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);

  // Colour-map textures: 256 x 1, linear filtering (matches MapColor's interpolation).
  glGenTextures(2, cmap_tex);
  for (int k = 0; k < 2; ++k) {
    const auto& table = ColormapTable(static_cast<ColormapKind>(k));
    std::vector<uint8_t> rgba(256 * 4);
    for (size_t i = 0; i < 256; ++i) {
      rgba[i * 4] = table[i].r;
      rgba[i * 4 + 1] = table[i].g;
      rgba[i * 4 + 2] = table[i].b;
      rgba[i * 4 + 3] = 255;
    }
    glBindTexture(GL_TEXTURE_2D, cmap_tex[k]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glGenTextures(1, &atlas_tex);
  glGenTextures(1, &data_tex);
  glGenTextures(1, &mask_tex);

  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  GLint max_texture_samples = 1;
  glGetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &max_texture_samples);
  max_samples = std::min(max_samples, max_texture_samples);
  samples = std::clamp(requested_samples, 1, std::max(1, static_cast<int>(max_samples)));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  CheckGl("renderer initialisation");
}

void GpuState::EnsureTargets(int w, int h) {
  if (w == target_w && h == target_h) return;
  if (fbo_ms != 0) {
    glDeleteFramebuffers(1, &fbo_ms);
    glDeleteTextures(1, &tex_color_ms);
    glDeleteRenderbuffers(1, &rb_depth_ms);
    glDeleteFramebuffers(1, &fbo_resolve);
    glDeleteRenderbuffers(1, &rb_color);
  }
  glGenFramebuffers(1, &fbo_ms);
  glGenTextures(1, &tex_color_ms);
  glGenRenderbuffers(1, &rb_depth_ms);
  glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, tex_color_ms);
  glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples, GL_RGBA8, w, h, GL_TRUE);
  glBindRenderbuffer(GL_RENDERBUFFER, rb_depth_ms);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_ms);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE,
                         tex_color_ms, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, rb_depth_ms);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw NumericalError("multisampled framebuffer " + std::to_string(w) + "x" + std::to_string(h) +
                         " incomplete");
  }
  glGenFramebuffers(1, &fbo_resolve);
  glGenRenderbuffers(1, &rb_color);
  glBindRenderbuffer(GL_RENDERBUFFER, rb_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_resolve);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_color);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw NumericalError("resolve framebuffer incomplete");
  }
  target_w = w;
  target_h = h;
  CheckGl("framebuffer allocation");
}

void GpuState::Destroy() {
  if (fbo_ms != 0) {
    glDeleteFramebuffers(1, &fbo_ms);
    glDeleteTextures(1, &tex_color_ms);
    glDeleteRenderbuffers(1, &rb_depth_ms);
    glDeleteFramebuffers(1, &fbo_resolve);
    glDeleteRenderbuffers(1, &rb_color);
  }
  glDeleteTextures(2, cmap_tex);
  glDeleteTextures(1, &atlas_tex);
  glDeleteTextures(1, &data_tex);
  glDeleteTextures(1, &mask_tex);
  glDeleteBuffers(1, &vbo);
  glDeleteBuffers(1, &mesh_vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteVertexArrays(1, &mesh_vao);
  for (GLuint p : {prog_solid, prog_text, prog_field, prog_mesh, prog_resolve}) glDeleteProgram(p);
}

}  // namespace shoal::render::internal
