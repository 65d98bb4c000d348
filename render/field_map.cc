#include "render/field_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/error.h"
#include "render/internal/axes.h"
#include "render/internal/colorbar.h"
#include "render/internal/map_overlay.h"
#include "render/marching_squares.h"
#include "render/ticks.h"

namespace shoal::render {
namespace {

using internal::Ink;
using internal::Style;

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

void DrawArrows(Canvas& c, const FieldMapLayout& L, const VectorField2D& e, int spacing) {
  double max_mag = 0;
  for (size_t i = 0; i < e.u.size(); ++i) {
    const double m = std::hypot(e.u[i], e.v[i]);
    if (std::isfinite(m)) max_mag = std::max(max_mag, m);
  }
  if (!(max_mag > 0)) return;
  const double len = spacing * 0.7;
  const Color fill = Color{1, 1, 1, 0.9f};
  for (double py = L.plot_y0 + 0.5 * spacing; py < L.plot_y1; py += spacing) {
    for (double px = L.plot_x0 + 0.5 * spacing; px < L.plot_x1; px += spacing) {
      const double u = L.u0 + (px - L.plot_x0) / (L.plot_x1 - L.plot_x0) * (L.u1 - L.u0);
      const double v = L.v0 + (L.plot_y1 - py) / (L.plot_y1 - L.plot_y0) * (L.v1 - L.v0);
      const int i = std::clamp(static_cast<int>((u - e.x0) / e.dx), 0, e.nx - 1);
      const int j = std::clamp(static_cast<int>((v - e.y0) / e.dy), 0, e.ny - 1);
      const size_t k = static_cast<size_t>(i) + static_cast<size_t>(e.nx) * static_cast<size_t>(j);
      const double eu = e.u[k], ev = e.v[k], m = std::hypot(eu, ev);
      if (!std::isfinite(m) || m < 1e-4 * max_mag) continue;
      // Screen direction: world v points up, pixel y down.
      const double dx = eu / m * len * 0.5, dy = -ev / m * len * 0.5;
      c.Arrow({px - dx, py - dy}, {px + dx, py + dy}, 1.4, len * 0.35, fill);
    }
  }
}

// E at world point (u, v) by bilinear interpolation between cell centres; false outside the
// grid or next to a cell without data.
bool SampleE(const VectorField2D& e, double u, double v, double* eu, double* ev) {
  const double s = (u - e.x0) / e.dx - 0.5, t = (v - e.y0) / e.dy - 0.5;
  if (!(s >= -0.5 && t >= -0.5 && s <= e.nx - 0.5 && t <= e.ny - 0.5)) return false;
  const int i0 = std::clamp(static_cast<int>(std::floor(s)), 0, e.nx - 2);
  const int j0 = std::clamp(static_cast<int>(std::floor(t)), 0, e.ny - 2);
  const double fs = std::clamp(s - i0, 0.0, 1.0), ft = std::clamp(t - j0, 0.0, 1.0);
  double su = 0, sv = 0;
  for (int dj = 0; dj < 2; ++dj) {
    for (int di = 0; di < 2; ++di) {
      const size_t k = static_cast<size_t>(i0 + di) + static_cast<size_t>(e.nx) * static_cast<size_t>(j0 + dj);
      const double w = (di ? fs : 1 - fs) * (dj ? ft : 1 - ft);
      if (!std::isfinite(e.u[k]) || !std::isfinite(e.v[k])) return false;
      su += w * e.u[k];
      sv += w * e.v[k];
    }
  }
  *eu = su;
  *ev = sv;
  return true;
}

// Field lines: from seeds on a small circle around each "+" electrode, integrate the unit
// direction of E with the midpoint rule (step half a cell) until the line leaves the grid,
// meets a cell without data, reaches a "−" electrode or stalls.
void DrawFieldLines(Canvas& c, const FieldMapLayout& L, const VectorField2D& e,
                    const SliceScene& scene, int per_electrode) {
  const double h = 0.5 * std::min(e.dx, e.dy);
  const double r0 = 1.5 * std::max(e.dx, e.dy);
  const int max_steps = static_cast<int>(4 * (e.nx * e.dx + e.ny * e.dy) / h);
  const Color ink = Color::Hex(0xffffff, 0.85f);
  for (const ElectrodeMark& src : scene.electrodes) {
    if (src.sign <= 0) continue;
    for (int k = 0; k < per_electrode; ++k) {
      const double th = 2 * std::numbers::pi * (k + 0.5) / per_electrode;
      double u = src.position[0] + r0 * std::cos(th), v = src.position[1] + r0 * std::sin(th);
      std::vector<Vec2> line{L.ToPixel(u, v)};
      for (int step = 0; step < max_steps; ++step) {
        double eu, ev, mu, mv;
        if (!SampleE(e, u, v, &eu, &ev)) break;
        double n = std::hypot(eu, ev);
        if (!(n > 0)) break;
        if (!SampleE(e, u + 0.5 * h * eu / n, v + 0.5 * h * ev / n, &mu, &mv)) break;
        n = std::hypot(mu, mv);
        if (!(n > 0)) break;
        u += h * mu / n;
        v += h * mv / n;
        line.push_back(L.ToPixel(u, v));
        bool sink = false;
        for (const ElectrodeMark& d : scene.electrodes) {
          sink = sink || (d.sign < 0 && std::hypot(d.position[0] - u, d.position[1] - v) < r0);
        }
        if (sink) break;
      }
      if (line.size() > 1) c.Polyline(line, 1.1, ink);
    }
  }
}

}  // namespace

ColorScale FieldMapScale(const ScalarField2D& f, const FieldMapOptions& o) {
  if (o.color_scale) return *o.color_scale;
  const QuantityInfo& q = Info(o.quantity);
  const ScaleKind kind = o.scale.value_or(q.default_scale);
  if (o.vmin.has_value() != o.vmax.has_value()) {
    throw InputError("field map colour range: give both vmin and vmax, or neither");
  }
  if (o.vmin) {
    // An explicit range is kept as given unless symmetric is asked for explicitly.
    const bool symmetric = o.symmetric.value_or(false);
    const double m = std::max(std::fabs(*o.vmin), std::fabs(*o.vmax));
    const double lo = symmetric ? -m : *o.vmin, hi = symmetric ? m : *o.vmax;
    const double lt = o.linthresh.value_or(m / std::pow(10.0, o.decades));
    return ColorScale(kind, lo, hi, lt);
  }
  ColorScale fitted = ColorScale::Fit(kind, f.values, o.symmetric.value_or(q.is_signed), o.decades);
  if (o.linthresh && kind == ScaleKind::kSymLog) {
    return ColorScale(kind, fitted.vmin(), fitted.vmax(), *o.linthresh);
  }
  return fitted;
}

std::string DefaultFieldMapTitle(const SliceScene& scene, const FieldMapOptions& o) {
  const QuantityInfo& q = Info(o.quantity);
  std::string t = scene.name.empty() ? "" : scene.name + " — ";
  return t + q.title + " " + q.symbol + " [" + q.unit + "], t = " + Fmt("%.3f", scene.time) + " s";
}

Image RenderFieldMap(Renderer& renderer, const ScalarField2D& f, const SliceScene& scene,
                     const FieldMapOptions& o, const VectorField2D* arrow_field) {
  if (o.isoline_target < 1) {
    throw InputError("isoline_target = " + std::to_string(o.isoline_target) + "; must be >= 1");
  }
  if (o.arrows && o.arrow_spacing < 8) {
    throw InputError("arrow_spacing = " + std::to_string(o.arrow_spacing) + " px; must be >= 8");
  }
  const FieldMapLayout L = ComputeFieldMapLayout(renderer, f, scene, o);
  const ColorScale scale = FieldMapScale(f, o);
  const QuantityInfo& q = Info(o.quantity);
  const ColormapKind cmap = o.colormap.value_or(q.colormap);
  const Style s = internal::MapStyle(o);

  Canvas c(renderer, L.width, L.height, {1, 1, 1, 1});
  // Field image.
  std::vector<float> t(f.values.size());
  for (size_t i = 0; i < t.size(); ++i) {
    const double v = f.values[i];
    t[i] = std::isfinite(v) ? static_cast<float>(scale.Normalize(v)) : NAN;
  }
  c.ColormappedImage(L.plot_x0, L.plot_y0, L.plot_x1, L.plot_y1, f.nx, f.ny, t, cmap, o.smooth,
                     Color::Hex(0xd9d9d9));

  // Isolines.
  std::vector<double> levels;
  if (o.isolines) {
    levels = scale.IsolineLevels(o.isoline_target);
    const Color iso = Color::Hex(0x1a1a1a);
    for (double level : levels) {
      for (const IsoSegment& seg : Isolines(f, level)) {
        c.Line(L.ToPixel(seg.a[0], seg.a[1]), L.ToPixel(seg.b[0], seg.b[1]),
               level == 0.0 ? 1.6 : 0.9, iso);
      }
    }
  }

  // Arrows and field lines of E (given, or -grad phi of a potential map).
  if (o.arrows || o.field_lines) {
    VectorField2D derived;
    const VectorField2D* e = arrow_field;
    if (arrow_field != nullptr) {
      if (arrow_field->nx != f.nx || arrow_field->ny != f.ny ||
          arrow_field->u.size() != f.values.size() || arrow_field->v.size() != f.values.size()) {
        throw InputError("field map arrows: vector field grid differs from the scalar field's");
      }
    } else if (o.quantity == Quantity::kPotential) {
      derived = NegativeGradient(f);
      e = &derived;
    } else {
      throw InputError("field map arrows / field lines: quantity '" + q.name +
                       "' needs an explicit vector field (only 'phi' derives E itself)");
    }
    if (o.field_lines) {
      if (o.lines_per_electrode < 1 || o.lines_per_electrode > 360) {
        throw InputError("lines_per_electrode = " + std::to_string(o.lines_per_electrode) +
                         "; must be in [1, 360]");
      }
      DrawFieldLines(c, L, *e, scene, o.lines_per_electrode);
    }
    if (o.arrows) DrawArrows(c, L, *e, o.arrow_spacing);
  }

  internal::DrawBodies(c, L, scene, s);
  // Tank outline.
  {
    const Vec2 a = L.ToPixel(scene.tank_lo[0], scene.tank_lo[1]);
    const Vec2 b = L.ToPixel(scene.tank_hi[0], scene.tank_hi[1]);
    c.StrokeRect(a.x, b.y, b.x, a.y, s.line_w * 1.5, Ink());
  }
  internal::DrawElectrodes(c, L, scene, s);
  internal::DrawScaleBar(c, L, s);
  internal::DrawElectrodeLegend(c, L, scene, s);

  // Axes in metres around the plot.
  if (o.axes) {
    internal::Frame fr{L.plot_x0, L.plot_y0, L.plot_x1, L.plot_y1, L.u0, L.u1, L.v0, L.v1};
    internal::DrawAxes(c, fr, s, f.u_label + " [m]", f.v_label + " [m]", false);
  }
  // The colour bar, with an arrow at each end the data go beyond.
  internal::ColorBarExtend extend;
  for (double v : f.values) {
    if (!std::isfinite(v)) continue;
    extend.low = extend.low || v < scale.vmin();
    extend.high = extend.high || v > scale.vmax();
  }
  internal::DrawColorBar(c, L.bar_x0, L.bar_y0, L.bar_x1, L.bar_y1, scale, cmap, levels,
                         internal::MapColorBarTitle(o), s, extend);
  internal::DrawTitleLines(c, s, o.title.empty() ? DefaultFieldMapTitle(scene, o) : o.title,
                           internal::MapSublines(o), L.title_y, 0.5 * L.width);
  return c.Finish();
}

PngMetadata FieldMapMetadata(const SliceScene& scene, const FieldMapOptions& o) {
  return MakePngMetadata(scene.name, scene.time, ToString(o.quantity));
}

void WriteFieldMapPng(Renderer& renderer, const std::filesystem::path& path,
                      const ScalarField2D& field, const SliceScene& scene,
                      const FieldMapOptions& options, const VectorField2D* arrow_field) {
  WritePng(path, RenderFieldMap(renderer, field, scene, options, arrow_field),
           FieldMapMetadata(scene, options));
}

}  // namespace shoal::render
