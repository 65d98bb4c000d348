#include "render/canvas.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "render/gl_context.h"
#include "render/internal/gpu_state.h"

namespace shoal::render {
namespace {

constexpr int kMaxCanvasSide = 8192;

Vec2 Sub(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 Normalized(Vec2 v) {
  const double n = std::hypot(v.x, v.y);
  return n > 0 ? Vec2{v.x / n, v.y / n} : Vec2{0, 0};
}

}  // namespace

Color Color::Hex(uint32_t rgb, float alpha) {
  return {static_cast<float>((rgb >> 16) & 0xff) / 255.0f,
          static_cast<float>((rgb >> 8) & 0xff) / 255.0f, static_cast<float>(rgb & 0xff) / 255.0f,
          alpha};
}

Canvas::Canvas(Renderer& renderer, int width, int height, Color bg)
    : renderer_(renderer), width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxCanvasSide || height > kMaxCanvasSide) {
    throw InputError("picture size " + std::to_string(width) + "x" + std::to_string(height) +
                     " px: each side must be in [1, " + std::to_string(kMaxCanvasSide) + "]");
  }
  renderer_.context_->MakeCurrent();
  auto& gpu = *renderer_.gpu_;
  gpu.EnsureTargets(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, gpu.fbo_ms);
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_MULTISAMPLE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glClearColor(bg.r, bg.g, bg.b, 1.0f);
  glClearDepth(1.0);
  glClearStencil(0);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xff);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  vertices_.reserve(1 << 16);
}

Canvas::~Canvas() = default;

void Canvas::Begin(Batch kind) {
  if (batch_ != kind) Flush();
  batch_ = kind;
}

void Canvas::PushSolid(double x, double y, Color c) {
  vertices_.insert(vertices_.end(), {static_cast<float>(x), static_cast<float>(y), 0.f, 0.f, c.r,
                                     c.g, c.b, c.a});
}

void Canvas::Flush() {
  if (batch_ == Batch::kNone || vertices_.empty()) {
    vertices_.clear();
    return;
  }
  auto& gpu = *renderer_.gpu_;
  GLuint prog = gpu.prog_solid;
  if (batch_ == Batch::kText) {
    prog = gpu.prog_text;
    FontAtlas& font = renderer_.font();
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gpu.atlas_tex);
    if (gpu.atlas_generation != font.generation()) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, FontAtlas::kAtlasSize, FontAtlas::kAtlasSize, 0,
                   GL_RED, GL_UNSIGNED_BYTE, font.pixels().data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      gpu.atlas_generation = font.generation();
    }
  }
  glUseProgram(prog);
  glUniform2f(glGetUniformLocation(prog, "u_size"), static_cast<float>(width_),
              static_cast<float>(height_));
  if (batch_ == Batch::kText) glUniform1i(glGetUniformLocation(prog, "u_atlas"), 0);
  glBindVertexArray(gpu.vao);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(float)),
               vertices_.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices_.size() / 8));
  vertices_.clear();
  batch_ = Batch::kNone;
}

void Canvas::FillRect(double x0, double y0, double x1, double y1, Color c) {
  Begin(Batch::kSolid);
  PushSolid(x0, y0, c);
  PushSolid(x1, y0, c);
  PushSolid(x1, y1, c);
  PushSolid(x0, y0, c);
  PushSolid(x1, y1, c);
  PushSolid(x0, y1, c);
}

void Canvas::StrokeRect(double x0, double y0, double x1, double y1, double w, Color c) {
  Polyline({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, w, c, true);
}

void Canvas::FillTriangles(const std::vector<Vec2>& p, Color c) {
  Begin(Batch::kSolid);
  for (size_t i = 0; i + 2 < p.size(); i += 3) {
    PushSolid(p[i].x, p[i].y, c);
    PushSolid(p[i + 1].x, p[i + 1].y, c);
    PushSolid(p[i + 2].x, p[i + 2].y, c);
  }
}

void Canvas::StencilPolygon(const std::vector<Vec2>& p) {
  // Stencil-then-cover: a triangle fan with INVERT leaves odd coverage inside any simple polygon.
  Flush();
  glEnable(GL_STENCIL_TEST);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glStencilFunc(GL_ALWAYS, 0, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
  Begin(Batch::kSolid);
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    PushSolid(p[0].x, p[0].y, {});
    PushSolid(p[i].x, p[i].y, {});
    PushSolid(p[i + 1].x, p[i + 1].y, {});
  }
  Flush();
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glStencilFunc(GL_NOTEQUAL, 0, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
}

void Canvas::FillPolygon(const std::vector<Vec2>& p, Color c) {
  if (p.size() < 3) return;
  StencilPolygon(p);
  double x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
  for (const Vec2& q : p) {
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  }
  // Cover pass: paints where the stencil is odd and zeroes it again (no full-screen clear).
  glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
  FillRect(x0 - 1, y0 - 1, x1 + 1, y1 + 1, c);
  Flush();
  glDisable(GL_STENCIL_TEST);
}

void Canvas::HatchPolygon(const std::vector<Vec2>& p, double spacing, double w, Color c) {
  if (p.size() < 3 || !(spacing > 0)) return;
  StencilPolygon(p);
  double x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
  for (const Vec2& q : p) {
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  }
  // Lines x - y = const (45 degrees, rising to the right on screen), anchored to the pixel grid
  // so that hatching is identical wherever the polygon is.
  const double k0 = std::floor((x0 - y1) / spacing), k1 = std::ceil((x1 - y0) / spacing);
  for (double k = k0; k <= k1; k += 1) {
    const double d = k * spacing;  // x - y = d
    Line({y0 - 2 + d, y0 - 2}, {y1 + 2 + d, y1 + 2}, w, c);
  }
  Flush();
  // Reset the stencil over the polygon's bounding box only.
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glStencilFunc(GL_ALWAYS, 0, 0xff);
  glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
  FillRect(x0 - 1, y0 - 1, x1 + 1, y1 + 1, {});
  Flush();
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDisable(GL_STENCIL_TEST);
}

void Canvas::Line(Vec2 a, Vec2 b, double w, Color c) {
  const Vec2 d = Normalized(Sub(b, a));
  const Vec2 n{-d.y * w * 0.5, d.x * w * 0.5};
  Begin(Batch::kSolid);
  PushSolid(a.x + n.x, a.y + n.y, c);
  PushSolid(b.x + n.x, b.y + n.y, c);
  PushSolid(b.x - n.x, b.y - n.y, c);
  PushSolid(a.x + n.x, a.y + n.y, c);
  PushSolid(b.x - n.x, b.y - n.y, c);
  PushSolid(a.x - n.x, a.y - n.y, c);
}

void Canvas::Polyline(const std::vector<Vec2>& pts, double w, Color c, bool closed) {
  // Drop repeated points (zero-length segments have no direction).
  std::vector<Vec2> p;
  p.reserve(pts.size());
  for (const Vec2& q : pts) {
    if (p.empty() || std::hypot(q.x - p.back().x, q.y - p.back().y) > 1e-9) p.push_back(q);
  }
  if (closed && p.size() > 2 && std::hypot(p[0].x - p.back().x, p[0].y - p.back().y) <= 1e-9) {
    p.pop_back();
  }
  const size_t n = p.size();
  if (n < 2) return;
  const double hw = 0.5 * w;
  // Offset vector at each vertex: the mitre of the adjacent segment normals.
  std::vector<Vec2> off(n);
  auto seg_normal = [&](size_t i) {  // normal of segment i -> i+1
    const Vec2 d = Normalized(Sub(p[(i + 1) % n], p[i]));
    return Vec2{-d.y, d.x};
  };
  for (size_t i = 0; i < n; ++i) {
    const bool has_prev = closed || i > 0, has_next = closed || i + 1 < n;
    Vec2 m;
    if (has_prev && has_next) {
      const Vec2 n0 = seg_normal((i + n - 1) % n), n1 = seg_normal(i);
      m = Normalized({n0.x + n1.x, n0.y + n1.y});
      const double cosine = m.x * n1.x + m.y * n1.y;
      const double len = cosine > 0.25 ? hw / cosine : hw * 4;  // mitre limit 4w
      m = {m.x * len, m.y * len};
      if (!(std::isfinite(m.x) && std::isfinite(m.y)) || (m.x == 0 && m.y == 0)) {
        m = {n1.x * hw, n1.y * hw};
      }
    } else {
      const Vec2 nn = seg_normal(has_next ? i : i - 1);
      m = {nn.x * hw, nn.y * hw};
    }
    off[i] = m;
  }
  Begin(Batch::kSolid);
  const size_t segments = closed ? n : n - 1;
  for (size_t s = 0; s < segments; ++s) {
    const size_t i = s, j = (s + 1) % n;
    const Vec2 a0{p[i].x + off[i].x, p[i].y + off[i].y}, a1{p[i].x - off[i].x, p[i].y - off[i].y};
    const Vec2 b0{p[j].x + off[j].x, p[j].y + off[j].y}, b1{p[j].x - off[j].x, p[j].y - off[j].y};
    PushSolid(a0.x, a0.y, c);
    PushSolid(b0.x, b0.y, c);
    PushSolid(b1.x, b1.y, c);
    PushSolid(a0.x, a0.y, c);
    PushSolid(b1.x, b1.y, c);
    PushSolid(a1.x, a1.y, c);
  }
}

void Canvas::DashedPolyline(const std::vector<Vec2>& p, double w, double dash, double gap,
                            Color c) {
  if (!(dash > 0) || gap < 0) return;
  double phase = 0;  // position within the dash+gap period
  const double period = dash + gap;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec2 d = Sub(p[i + 1], p[i]);
    const double len = std::hypot(d.x, d.y);
    double s = 0;
    while (s < len) {
      const bool on = phase < dash;
      const double step = std::min(len - s, on ? dash - phase : period - phase);
      if (on) {
        const Vec2 a{p[i].x + d.x * s / len, p[i].y + d.y * s / len};
        const Vec2 b{p[i].x + d.x * (s + step) / len, p[i].y + d.y * (s + step) / len};
        Line(a, b, w, c);
      }
      s += step;
      phase = std::fmod(phase + step, period);
    }
  }
}

void Canvas::FillCircle(Vec2 o, double r, Color c) {
  const int n = std::clamp(static_cast<int>(r * 2.5), 16, 96);
  Begin(Batch::kSolid);
  for (int k = 0; k < n; ++k) {
    const double a0 = 2 * std::numbers::pi * k / n, a1 = 2 * std::numbers::pi * (k + 1) / n;
    PushSolid(o.x, o.y, c);
    PushSolid(o.x + r * std::cos(a0), o.y + r * std::sin(a0), c);
    PushSolid(o.x + r * std::cos(a1), o.y + r * std::sin(a1), c);
  }
}

void Canvas::StrokeCircle(Vec2 o, double r, double w, Color c) {
  const int n = std::clamp(static_cast<int>(r * 2.5), 16, 96);
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    p.push_back({o.x + r * std::cos(a), o.y + r * std::sin(a)});
  }
  Polyline(p, w, c, true);
}

void Canvas::Arrow(Vec2 tail, Vec2 tip, double w, double head, Color c) {
  const Vec2 d = Normalized(Sub(tip, tail));
  const double len = std::hypot(tip.x - tail.x, tip.y - tail.y);
  head = std::min(head, len);
  const Vec2 base{tip.x - d.x * head, tip.y - d.y * head};
  Line(tail, {base.x + d.x * 0.5, base.y + d.y * 0.5}, w, c);
  const Vec2 n{-d.y * head * 0.45, d.x * head * 0.45};
  FillTriangles({tip, {base.x + n.x, base.y + n.y}, {base.x - n.x, base.y - n.y}}, c);
}

TextExtent Canvas::MeasureText(std::string_view utf8, int px) {
  return renderer_.font().Measure(utf8, px);
}

FontAtlas& Canvas::font() { return renderer_.font(); }

void Canvas::Text(double x, double y, std::string_view utf8, int px, Color c, HAlign h, VAlign v,
                  bool rotate90) {
  FontAtlas& font = renderer_.font();
  const TextExtent e = font.Measure(utf8, px);
  // Offsets along the text direction (dx) and down from the anchor (dy), unrotated.
  double dx = h == HAlign::kLeft ? 0 : h == HAlign::kCenter ? -0.5 * e.width : -e.width;
  double dy = 0;  // baseline offset below anchor
  switch (v) {
    case VAlign::kTop:
      dy = e.ascent;
      break;
    case VAlign::kMiddle:
      dy = 0.5 * (e.ascent - e.descent);
      break;
    case VAlign::kBaseline:
      dy = 0;
      break;
    case VAlign::kBottom:
      dy = -e.descent;
      break;
  }
  const double ax = std::round(x), ay = std::round(y);
  dx = std::round(dx);
  dy = std::round(dy);
  Begin(Batch::kText);
  const float inv = 1.0f / FontAtlas::kAtlasSize;
  double pen = dx;
  for (char32_t cp : DecodeUtf8(utf8)) {
    const FontAtlas::Glyph& g = font.Get(cp, px);
    if (batch_ != Batch::kText) Begin(Batch::kText);
    if (g.w > 0 && g.h > 0) {
      // Glyph rectangle in text-local coordinates (x along text, y down).
      const double lx0 = std::round(pen) + g.left, ly0 = dy - g.top;
      const double lx1 = lx0 + g.w, ly1 = ly0 + g.h;
      const float u0 = static_cast<float>(g.x) * inv, v0 = static_cast<float>(g.y) * inv;
      const float u1 = static_cast<float>(g.x + g.w) * inv, v1 = static_cast<float>(g.y + g.h) * inv;
      auto put = [&](double lx, double ly, float u, float vv) {
        // Rotation by 90 degrees counter-clockwise on screen: (lx, ly) -> (ly, -lx).
        const double sx = rotate90 ? ax + ly : ax + lx;
        const double sy = rotate90 ? ay - lx : ay + ly;
        vertices_.insert(vertices_.end(), {static_cast<float>(sx), static_cast<float>(sy), u, vv,
                                           c.r, c.g, c.b, c.a});
      };
      put(lx0, ly0, u0, v0);
      put(lx1, ly0, u1, v0);
      put(lx1, ly1, u1, v1);
      put(lx0, ly0, u0, v0);
      put(lx1, ly1, u1, v1);
      put(lx0, ly1, u0, v1);
    }
    pen += g.advance;
  }
}

void Canvas::ColormappedImage(double x0, double y0, double x1, double y1, int nx, int ny,
                              const std::vector<float>& t, ColormapKind cmap, bool smooth,
                              Color mask) {
  SHOAL_CHECK(nx > 0 && ny > 0 && t.size() == static_cast<size_t>(nx) * static_cast<size_t>(ny))
      << "image " << nx << "x" << ny << " with " << t.size() << " values";
  Flush();
  // RG texture: R = t (non-finite replaced by the mean of finite neighbours so that bilinear
  // filtering near masked cells stays sensible), G = 1 where data exist.
  std::vector<float> rg(t.size() * 2);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const size_t k = static_cast<size_t>(i) + static_cast<size_t>(nx) * static_cast<size_t>(j);
      float v = t[k];
      float valid = 1.0f;
      if (!std::isfinite(v)) {
        valid = 0.0f;
        double sum = 0;
        int cnt = 0;
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            const int ii = i + di, jj = j + dj;
            if (ii < 0 || jj < 0 || ii >= nx || jj >= ny) continue;
            const float w = t[static_cast<size_t>(ii) + static_cast<size_t>(nx) * static_cast<size_t>(jj)];
            if (std::isfinite(w)) {
              sum += w;
              ++cnt;
            }
          }
        }
        v = cnt > 0 ? static_cast<float>(sum / cnt) : 0.0f;
      }
      rg[2 * k] = v;
      rg[2 * k + 1] = valid;
    }
  }
  auto& gpu = *renderer_.gpu_;
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, gpu.data_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, nx, ny, 0, GL_RG, GL_FLOAT, rg.data());
  const GLint filter = smooth ? GL_LINEAR : GL_NEAREST;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, gpu.cmap_tex[static_cast<int>(cmap)]);
  glUseProgram(gpu.prog_field);
  glUniform2f(glGetUniformLocation(gpu.prog_field, "u_size"), static_cast<float>(width_),
              static_cast<float>(height_));
  glUniform1i(glGetUniformLocation(gpu.prog_field, "u_data"), 0);
  glUniform1i(glGetUniformLocation(gpu.prog_field, "u_cmap"), 1);
  glUniform4f(glGetUniformLocation(gpu.prog_field, "u_mask"), mask.r, mask.g, mask.b, mask.a);
  // Texture row 0 is the bottom (world y up): v = 0 at the bottom edge y1.
  const float q[] = {
      static_cast<float>(x0), static_cast<float>(y1), 0, 0, 1, 1, 1, 1,
      static_cast<float>(x1), static_cast<float>(y1), 1, 0, 1, 1, 1, 1,
      static_cast<float>(x1), static_cast<float>(y0), 1, 1, 1, 1, 1, 1,
      static_cast<float>(x0), static_cast<float>(y1), 0, 0, 1, 1, 1, 1,
      static_cast<float>(x1), static_cast<float>(y0), 1, 1, 1, 1, 1, 1,
      static_cast<float>(x0), static_cast<float>(y0), 0, 1, 1, 1, 1, 1,
  };
  glBindVertexArray(gpu.vao);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof(q), q, GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glActiveTexture(GL_TEXTURE0);
}

void Canvas::AlphaImage(double x0, double y0, double x1, double y1, int w, int h,
                        const std::vector<uint8_t>& alpha, Color c) {
  SHOAL_CHECK(w > 0 && h > 0 && alpha.size() == static_cast<size_t>(w) * static_cast<size_t>(h))
      << "alpha image " << w << "x" << h << " with " << alpha.size() << " values";
  Flush();
  auto& gpu = *renderer_.gpu_;
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, gpu.mask_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, w, h, 0, GL_RED, GL_UNSIGNED_BYTE, alpha.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glUseProgram(gpu.prog_text);
  glUniform2f(glGetUniformLocation(gpu.prog_text, "u_size"), static_cast<float>(width_),
              static_cast<float>(height_));
  glUniform1i(glGetUniformLocation(gpu.prog_text, "u_atlas"), 0);
  const float X0 = static_cast<float>(x0), X1 = static_cast<float>(x1);
  const float Y0 = static_cast<float>(y0), Y1 = static_cast<float>(y1);
  const float q[] = {X0, Y0, 0, 0, c.r, c.g, c.b, c.a, X1, Y0, 1, 0, c.r, c.g, c.b, c.a,
                     X1, Y1, 1, 1, c.r, c.g, c.b, c.a, X0, Y0, 0, 0, c.r, c.g, c.b, c.a,
                     X1, Y1, 1, 1, c.r, c.g, c.b, c.a, X0, Y1, 0, 1, c.r, c.g, c.b, c.a};
  glBindVertexArray(gpu.vao);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof(q), q, GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  // The atlas must be re-bound before the next text batch.
  gpu.atlas_generation = ~uint64_t{0};
}

void Canvas::ClearDepth() {
  Flush();
  glClear(GL_DEPTH_BUFFER_BIT);
}

void Canvas::DrawMesh(const Mesh3D& mesh, const std::array<float, 16>& view,
                      const std::array<float, 16>& projection, double x0, double y0, double x1,
                      double y1, const MeshStyle& style) {
  const size_t n = mesh.positions.size() / 3;
  SHOAL_CHECK(mesh.colors.size() == n * 4 && (mesh.normals.size() == n * 3 || !style.lit))
      << "mesh arrays disagree: " << n << " vertices";
  if (n == 0) return;
  Flush();
  auto& gpu = *renderer_.gpu_;
  std::vector<float> interleaved(n * 10);
  for (size_t i = 0; i < n; ++i) {
    float* o = &interleaved[i * 10];
    o[0] = mesh.positions[i * 3];
    o[1] = mesh.positions[i * 3 + 1];
    o[2] = mesh.positions[i * 3 + 2];
    o[3] = style.lit ? mesh.normals[i * 3] : 0.f;
    o[4] = style.lit ? mesh.normals[i * 3 + 1] : 0.f;
    o[5] = style.lit ? mesh.normals[i * 3 + 2] : 1.f;
    for (int k = 0; k < 4; ++k) o[6 + k] = mesh.colors[i * 4 + static_cast<size_t>(k)];
  }
  glViewport(static_cast<GLint>(std::lround(x0)), static_cast<GLint>(std::lround(height_ - y1)),
             static_cast<GLsizei>(std::lround(x1 - x0)), static_cast<GLsizei>(std::lround(y1 - y0)));
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(style.depth_write ? GL_TRUE : GL_FALSE);
  glUseProgram(gpu.prog_mesh);
  glUniformMatrix4fv(glGetUniformLocation(gpu.prog_mesh, "u_view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(gpu.prog_mesh, "u_proj"), 1, GL_FALSE, projection.data());
  glUniform1i(glGetUniformLocation(gpu.prog_mesh, "u_lit"), style.lit ? 1 : 0);
  glUniform3f(glGetUniformLocation(gpu.prog_mesh, "u_light"), style.light_dir[0],
              style.light_dir[1], style.light_dir[2]);
  glBindVertexArray(gpu.mesh_vao);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.mesh_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
               interleaved.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(n));
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glViewport(0, 0, width_, height_);
}

Image Canvas::Finish() {
  SHOAL_CHECK(!finished_) << "Canvas::Finish called twice";
  finished_ = true;
  Flush();
  auto& gpu = *renderer_.gpu_;
  // Resolve: average each pixel's samples into the single-sample framebuffer.
  glBindFramebuffer(GL_FRAMEBUFFER, gpu.fbo_resolve);
  glViewport(0, 0, width_, height_);
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(gpu.prog_resolve);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, gpu.tex_color_ms);
  glUniform1i(glGetUniformLocation(gpu.prog_resolve, "u_ms"), 0);
  glUniform1i(glGetUniformLocation(gpu.prog_resolve, "u_samples"), gpu.samples);
  glBindVertexArray(gpu.vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_BLEND);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gpu.fbo_resolve);
  Image img;
  img.width = width_;
  img.height = height_;
  img.pixels.resize(static_cast<size_t>(width_) * static_cast<size_t>(height_) * 4);
  raw_.resize(img.pixels.size());
  std::vector<uint8_t>& raw = raw_;
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  internal::CheckGl("Canvas::Finish");
  // GL's origin is the bottom-left corner: flip rows so that row 0 is the top.
  const size_t row = static_cast<size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(raw.data() + static_cast<size_t>(height_ - 1 - y) * row, row,
                img.pixels.data() + static_cast<size_t>(y) * row);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, gpu.fbo_ms);
  return img;
}

}  // namespace shoal::render
