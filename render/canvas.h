#pragma once
/// A 2D (and simple 3D) drawing surface in pixel coordinates — origin at the top-left corner,
/// x to the right, y down — rendered with OpenGL into a multisampled framebuffer and read back
/// as an Image. Every picture in render/ is drawn through a Canvas. Primitives are batched and
/// drawn in call order (later calls paint over earlier ones).

#include <array>
#include <string_view>
#include <vector>

#include "render/colormap.h"
#include "render/image.h"
#include "render/renderer.h"

namespace shoal::render {

/// A colour with alpha, channels in [0, 1] (sRGB, not premultiplied).
struct Color {
  float r = 0, g = 0, b = 0, a = 1;
  /// From 0xRRGGBB and an alpha.
  static Color Hex(uint32_t rgb, float alpha = 1.0f);
  /// The same colour with another alpha.
  Color WithAlpha(float alpha) const { return {r, g, b, alpha}; }
};

/// A point in pixels (or, for 3D meshes, world units).
struct Vec2 {
  double x = 0, y = 0;
};

/// Horizontal placement of text relative to its anchor point.
enum class HAlign { kLeft, kCenter, kRight };
/// Vertical placement of text relative to its anchor point.
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

/// A triangle mesh for Canvas::DrawMesh: per-vertex positions and normals (world frame) and
/// colours; every three vertices form a triangle.
struct Mesh3D {
  std::vector<float> positions;  ///< x, y, z per vertex [m]
  std::vector<float> normals;    ///< unit normal per vertex (ignored when not lit)
  std::vector<float> colors;     ///< r, g, b, a per vertex
};

/// How DrawMesh shades and blends.
struct MeshStyle {
  bool lit = true;                        ///< Lambert + Blinn-Phong from a head light
  bool depth_write = true;                ///< false for transparent surfaces
  std::array<float, 3> light_dir{0.3f, 0.5f, 1.0f};  ///< towards the light, eye frame
};

/// One picture being drawn. Create from a Renderer, draw, then Finish() to get the pixels.
class Canvas {
 public:
  /// A width x height picture filled with `background` (opaque). Throws InputError for sizes
  /// outside [1, 8192].
  Canvas(Renderer& renderer, int width, int height, Color background = {1, 1, 1, 1});
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // ---- Solid primitives ----
  /// Axis-aligned rectangle [x0, x1] x [y0, y1].
  void FillRect(double x0, double y0, double x1, double y1, Color c);
  /// Outline of a rectangle, line width `w` centred on the edges.
  void StrokeRect(double x0, double y0, double x1, double y1, double w, Color c);
  /// Triangles (three points each).
  void FillTriangles(const std::vector<Vec2>& points, Color c);
  /// Any simple polygon (convex or not), via the stencil buffer.
  void FillPolygon(const std::vector<Vec2>& points, Color c);
  /// Parallel lines at 45 degrees, `spacing` px apart and `w` px wide, clipped to the polygon.
  void HatchPolygon(const std::vector<Vec2>& points, double spacing, double w, Color c);
  /// A straight line of width w [px].
  void Line(Vec2 a, Vec2 b, double w, Color c);
  /// Connected line segments; `closed` joins the last point to the first. Joins are mitred up
  /// to 4w so thick lines show no gaps.
  void Polyline(const std::vector<Vec2>& points, double w, Color c, bool closed = false);
  /// A dashed polyline (dash and gap lengths in px along the line).
  void DashedPolyline(const std::vector<Vec2>& points, double w, double dash, double gap, Color c);
  /// Filled disc.
  void FillCircle(Vec2 centre, double radius, Color c);
  /// Circle outline.
  void StrokeCircle(Vec2 centre, double radius, double w, Color c);
  /// An arrow from `tail` to `tip` with a triangular head of length `head` [px].
  void Arrow(Vec2 tail, Vec2 tip, double w, double head, Color c);

  // ---- Text ----
  /// Draws UTF-8 text with its anchor at (x, y); `rotate90` turns it counter-clockwise (for
  /// vertical axis labels; alignment then applies along the rotated text). Glyph quads are
  /// snapped to whole pixels so text stays sharp.
  void Text(double x, double y, std::string_view utf8, int px, Color c, HAlign h = HAlign::kLeft,
            VAlign v = VAlign::kBaseline, bool rotate90 = false);
  /// Extent of text at `px` (see FontAtlas::Measure).
  TextExtent MeasureText(std::string_view utf8, int px);
  /// The font all text is drawn with (for layouts measured before drawing).
  FontAtlas& font();

  // ---- Images ----
  /// A colour-mapped scalar image filling [x0, x1] x [y0, y1] px. `t` holds nx*ny colour-map
  /// positions in [0, 1], index i + nx*j with j = 0 the BOTTOM row (world y up); non-finite t
  /// is drawn in `mask`. `smooth` interpolates bilinearly between cell centres, else each cell
  /// is a flat block.
  void ColormappedImage(double x0, double y0, double x1, double y1, int nx, int ny,
                        const std::vector<float>& t, ColormapKind cmap, bool smooth, Color mask);

  /// A coverage image filling [x0, x1] x [y0, y1] px: w x h alpha values (0..255, row 0 at the
  /// top) painted in colour `c` (its alpha multiplies), one texel per cell, no filtering.
  void AlphaImage(double x0, double y0, double x1, double y1, int w, int h,
                  const std::vector<uint8_t>& alpha, Color c);

  // ---- 3D ----
  /// Clears the depth buffer (start of a 3D view).
  void ClearDepth();
  /// Draws a mesh with the column-major 4x4 matrices `view` (world -> eye) and `projection`
  /// (eye -> clip), into the viewport [x0, x1] x [y0, y1] px of the canvas.
  void DrawMesh(const Mesh3D& mesh, const std::array<float, 16>& view,
                const std::array<float, 16>& projection, double x0, double y0, double x1,
                double y1, const MeshStyle& style = {});

  /// Renders everything and returns the picture (top row first). The canvas can't be used
  /// afterwards.
  Image Finish();

 private:
  enum class Batch { kNone, kSolid, kText };
  void Flush();
  void Begin(Batch kind);
  void PushSolid(double x, double y, Color c);
  void StencilPolygon(const std::vector<Vec2>& points);

  Renderer& renderer_;
  int width_, height_;
  Batch batch_ = Batch::kNone;
  std::vector<float> vertices_;  // x, y, u, v, r, g, b, a
  std::vector<uint8_t> raw_;     // read-back buffer (bottom row first)
  bool finished_ = false;
};

}  // namespace shoal::render
