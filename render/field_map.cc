#include "render/field_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/error.h"
#include "render/internal/axes.h"
#include "render/internal/colorbar.h"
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

std::string DefaultTitle(const SliceScene& scene, const FieldMapOptions& o) {
  const QuantityInfo& q = Info(o.quantity);
  std::string t = scene.name.empty() ? "" : scene.name + " — ";
  return t + q.symbol + " (" + q.title + "), t = " + Fmt("%.3f", scene.time) + " s";
}

// The round length in cm for a scale bar about `target` metres long.
double ScaleBarLength(double target) {
  const double cm = target * 100;
  const double d = std::pow(10.0, std::floor(std::log10(cm)));
  double best = d;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * d <= cm) best = m * d;
  }
  return best / 100;
}

void DrawBodies(Canvas& c, const FieldMapLayout& L, const SliceScene& scene, const Style& s) {
  for (const BodySection& b : scene.bodies) {
    if (b.outline.size() < 3) {
      throw InputError("body '" + b.name + "': cross-section outline has " +
                       std::to_string(b.outline.size()) + " points; need >= 3");
    }
    std::vector<Vec2> px;
    px.reserve(b.outline.size());
    for (const auto& p : b.outline) px.push_back(L.ToPixel(p[0], p[1]));
    if (b.kind == BodyKind::kAuv) {
      c.FillPolygon(px, Color::Hex(0x3b3b3b));
      c.Polyline(px, s.line_w, Color::Hex(0xffffff), true);
    } else {
      c.FillPolygon(px, Color{1, 1, 1, 0.35f});
      c.HatchPolygon(px, std::max(6.0, s.tick_px * 0.55), 1.2, Ink());
      c.Polyline(px, s.line_w * 1.4, Ink(), true);
    }
  }
}

void DrawElectrodes(Canvas& c, const FieldMapLayout& L, const SliceScene& scene, const Style& s) {
  const double r = std::max(5.0, s.tick_px * 0.5);
  for (const ElectrodeMark& e : scene.electrodes) {
    const Vec2 p = L.ToPixel(e.position[0], e.position[1]);
    const bool plus = e.sign > 0;
    c.FillCircle(p, r + 1.5, Color::Hex(0xffffff));
    c.FillCircle(p, r, plus ? Color::Hex(0xc0392b) : Color::Hex(0x1f4e9c));
    const double a = r * 0.55, w = std::max(1.5, r * 0.28);
    c.Line({p.x - a, p.y}, {p.x + a, p.y}, w, Color::Hex(0xffffff));
    if (plus) c.Line({p.x, p.y - a}, {p.x, p.y + a}, w, Color::Hex(0xffffff));
  }
  // Labels after all markers so that no marker covers a label; one label per device at its
  // first electrode, placed above-right.
  std::vector<std::string> done;
  for (const ElectrodeMark& e : scene.electrodes) {
    if (e.device.empty() || std::find(done.begin(), done.end(), e.device) != done.end()) continue;
    done.push_back(e.device);
    const Vec2 p = L.ToPixel(e.position[0], e.position[1]);
    internal::HaloText(c, p.x + r + 3, p.y - r - 1, e.device, s.tick_px, Ink(), Color::Hex(0xffffff),
                       HAlign::kLeft, VAlign::kBottom);
  }
}

void DrawScaleBar(Canvas& c, const FieldMapLayout& L, const Style& s) {
  const double len = ScaleBarLength(0.2 * (L.u1 - L.u0));
  const double px_per_m = (L.plot_x1 - L.plot_x0) / (L.u1 - L.u0);
  const double bar = len * px_per_m;
  const double pad = 6, h = std::max(4.0, s.tick_px * 0.3);
  const double x0 = std::round(L.plot_x0 + 12), y1 = std::round(L.plot_y1 - 12);
  const std::string label = FormatTick(len * 100, len * 100 < 1 ? 0.1 : 1) + " cm";
  const double box_h = h + s.tick_px * 1.4 + 2 * pad;
  c.FillRect(x0, y1 - box_h, x0 + bar + 2 * pad, y1, Color{1, 1, 1, 0.8f});
  c.FillRect(x0 + pad, y1 - pad - h, x0 + pad + bar, y1 - pad, Ink());
  c.Text(x0 + pad + 0.5 * bar, y1 - pad - h - 3, label, s.tick_px, Ink(), HAlign::kCenter,
         VAlign::kBottom);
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

Vec2 FieldMapLayout::ToPixel(double u, double v) const {
  return {plot_x0 + (u - u0) / (u1 - u0) * (plot_x1 - plot_x0),
          plot_y1 - (v - v0) / (v1 - v0) * (plot_y1 - plot_y0)};
}

FieldMapLayout ComputeFieldMapLayout(const ScalarField2D& f, const FieldMapOptions& o) {
  if (o.width < 200 || o.height < 150) {
    throw InputError("field map size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " px: need at least 200x150");
  }
  ValidateField(f, "field map");
  const Style s = Style::ForSize(o.width, o.height);
  FieldMapLayout L{};
  L.u0 = f.x0;
  L.v0 = f.y0;
  L.u1 = f.x1();
  L.v1 = f.y1();
  L.font_px = s.tick_px;
  L.title_px = s.title_px;
  const double left = o.axes ? s.tick_px * 5.0 : s.tick_px;
  const double right = s.tick_px * 9.5;  // colour bar, its labels and its title
  const double top = s.title_px * (o.subtitle.empty() ? 2.6 : 3.6);
  const double bottom = o.axes ? s.tick_px * 4.4 : s.tick_px;
  const double aw = o.width - left - right, ah = o.height - top - bottom;
  const double k = std::min(aw / (L.u1 - L.u0), ah / (L.v1 - L.v0));  // px per metre
  const double w = std::floor((L.u1 - L.u0) * k), h = std::floor((L.v1 - L.v0) * k);
  L.plot_x0 = std::round(left + 0.5 * (aw - w));
  L.plot_y0 = std::round(top + 0.5 * (ah - h));
  L.title_y = std::round(0.5 * (ah - h) + s.title_px * 0.6);
  L.plot_x1 = L.plot_x0 + w;
  L.plot_y1 = L.plot_y0 + h;
  const double bar_w = std::round(s.tick_px * 1.4);
  L.bar_x0 = L.plot_x1 + std::round(s.tick_px * 1.6);
  L.bar_x1 = L.bar_x0 + bar_w;
  L.bar_y0 = L.plot_y0;
  L.bar_y1 = L.plot_y1;
  return L;
}

ColorScale FieldMapScale(const ScalarField2D& f, const FieldMapOptions& o) {
  const QuantityInfo& q = Info(o.quantity);
  const ScaleKind kind = o.scale.value_or(q.default_scale);
  if (o.vmin.has_value() != o.vmax.has_value()) {
    throw InputError("field map colour range: give both vmin and vmax, or neither");
  }
  if (o.vmin) {
    const double lt = o.linthresh.value_or(std::max(std::fabs(*o.vmin), std::fabs(*o.vmax)) /
                                           std::pow(10.0, o.decades));
    return ColorScale(kind, *o.vmin, *o.vmax, lt);
  }
  ColorScale fitted = ColorScale::Fit(kind, f.values, q.is_signed, o.decades);
  if (o.linthresh && kind == ScaleKind::kSymLog) {
    return ColorScale(kind, fitted.vmin(), fitted.vmax(), *o.linthresh);
  }
  return fitted;
}

Image RenderFieldMap(Renderer& renderer, const ScalarField2D& f, const SliceScene& scene,
                     const FieldMapOptions& o, const VectorField2D* arrow_field) {
  const FieldMapLayout L = ComputeFieldMapLayout(f, o);
  const ColorScale scale = FieldMapScale(f, o);
  const QuantityInfo& q = Info(o.quantity);
  const ColormapKind cmap = o.colormap.value_or(q.colormap);
  const Style s = Style::ForSize(o.width, o.height);
  if (o.isoline_target < 1) {
    throw InputError("isoline_target = " + std::to_string(o.isoline_target) + "; must be >= 1");
  }
  if (o.arrows && o.arrow_spacing < 8) {
    throw InputError("arrow_spacing = " + std::to_string(o.arrow_spacing) + " px; must be >= 8");
  }

  Canvas c(renderer, o.width, o.height, {1, 1, 1, 1});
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

  DrawBodies(c, L, scene, s);
  // Tank outline.
  {
    const Vec2 a = L.ToPixel(scene.tank_lo[0], scene.tank_lo[1]);
    const Vec2 b = L.ToPixel(scene.tank_hi[0], scene.tank_hi[1]);
    c.StrokeRect(a.x, b.y, b.x, a.y, s.line_w * 1.5, Ink());
  }
  DrawElectrodes(c, L, scene, s);
  if (o.scale_bar) DrawScaleBar(c, L, s);

  // Axes in metres around the plot.
  if (o.axes) {
    internal::Frame fr{L.plot_x0, L.plot_y0, L.plot_x1, L.plot_y1, L.u0, L.u1, L.v0, L.v1};
    internal::DrawAxes(c, fr, s, f.u_label + " [m]", f.v_label + " [m]", false);
  }
  internal::DrawColorBar(c, L.bar_x0, L.bar_y0, L.bar_x1, L.bar_y1, scale, cmap, levels, q, s);
  internal::DrawTitle(c, s, o.title.empty() ? DefaultTitle(scene, o) : o.title, o.subtitle,
                     L.title_y);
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
