#include "render/internal/map_overlay.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "render/ticks.h"

namespace shoal::render::internal {
namespace {

// Even-odd rule point-in-polygon.
bool Inside(const std::vector<Vec2>& poly, Vec2 p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

double Cross(Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

bool SegmentsCross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = Cross(c, d, a), d2 = Cross(c, d, b), d3 = Cross(a, b, c), d4 = Cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool PolygonTouchesBox(const std::vector<Vec2>& poly, const PixelBox& r) {
  if (poly.size() < 3) return false;
  for (const Vec2& p : poly) {
    if (p.x > r.x0 && p.x < r.x1 && p.y > r.y0 && p.y < r.y1) return true;
  }
  const Vec2 corners[4] = {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
  for (const Vec2& q : corners) {
    if (Inside(poly, q)) return true;
  }
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    for (int k = 0; k < 4; ++k) {
      if (SegmentsCross(a, b, corners[k], corners[(k + 1) % 4])) return true;
    }
  }
  return false;
}

// One marker: emitters a disc (red +, blue −), receivers a square (amber), both with a white
// rim and the sign in white (emitters) or ink (receivers).
void DrawMarker(Canvas& c, Vec2 p, double r, int sign, ElectrodeRole role) {
  const bool plus = sign > 0;
  const double a = r * 0.55, w = std::max(1.5, r * 0.28);
  Color glyph = Color::Hex(0xffffff);
  if (role == ElectrodeRole::kReceiver) {
    const double h = r;  // half side: as wide and tall as the disc
    c.FillRect(p.x - h - 1.5, p.y - h - 1.5, p.x + h + 1.5, p.y + h + 1.5, Color::Hex(0xffffff));
    c.FillRect(p.x - h, p.y - h, p.x + h, p.y + h, ReceiverColor());
    glyph = Ink();
  } else {
    c.FillCircle(p, r + 1.5, Color::Hex(0xffffff));
    c.FillCircle(p, r, plus ? EmitterPlusColor() : EmitterMinusColor());
  }
  c.Line({p.x - a, p.y}, {p.x + a, p.y}, w, glyph);
  if (plus) c.Line({p.x, p.y - a}, {p.x, p.y + a}, w, glyph);
}

std::string RoleName(ElectrodeRole role) {
  return role == ElectrodeRole::kReceiver ? "receiver" : "emitter";
}

}  // namespace

Style MapStyle(const FieldMapOptions& o) {
  return Style::ForSize(o.width, o.height == 0 ? o.width : o.height);
}

std::string MapColorBarTitle(const FieldMapOptions& o) {
  const QuantityInfo& q = Info(o.quantity);
  return q.symbol + " [" + q.unit + "]" + (o.unit_current ? " at 1 A" : "");
}

std::vector<std::string> MapSublines(const FieldMapOptions& o) {
  std::vector<std::string> lines;
  for (const std::string& l : {o.subtitle, o.caption}) {
    if (!l.empty()) lines.push_back(l);
  }
  if (o.unit_current) lines.push_back("unit current: 1 A per emitter");
  return lines;
}

bool BoxTouchesOverlay(const PixelBox& box, const OverlayShapes& shapes, double margin) {
  const PixelBox grown{box.x0 - margin, box.y0 - margin, box.x1 + margin, box.y1 + margin};
  for (const auto& poly : shapes.bodies) {
    if (PolygonTouchesBox(poly, grown)) return true;
  }
  for (const PixelBox& b : shapes.boxes) {
    if (grown.Intersects(b)) return true;
  }
  return false;
}

double ElectrodeRadius(const Style& s) { return std::max(5.0, s.tick_px * 0.5); }

std::vector<Vec2> BodyPixels(const FieldMapLayout& L, const BodySection& b) {
  std::vector<Vec2> px;
  px.reserve(b.outline.size());
  for (const auto& p : b.outline) px.push_back(L.ToPixel(p[0], p[1]));
  return px;
}

PixelBox DeviceLabelBox(FontAtlas& font, Vec2 p, const std::string& device, const Style& s) {
  const double r = ElectrodeRadius(s);
  const TextExtent e = font.Measure(device, s.tick_px);
  const double x0 = p.x + r + 3, y1 = p.y - r - 1;
  return {x0 - 1, y1 - e.ascent - e.descent - 1, x0 + e.width + 1, y1 + 1};
}

OverlayShapes MapOverlayShapes(FontAtlas& font, const FieldMapLayout& L, const SliceScene& scene,
                               const Style& s) {
  OverlayShapes o;
  for (const BodySection& b : scene.bodies) o.bodies.push_back(BodyPixels(L, b));
  const double r = ElectrodeRadius(s) + 1.5;
  std::vector<std::string> labelled;
  for (const ElectrodeMark& e : scene.electrodes) {
    const Vec2 p = L.ToPixel(e.position[0], e.position[1]);
    o.boxes.push_back({p.x - r, p.y - r, p.x + r, p.y + r});
    if (!e.device.empty() &&
        std::find(labelled.begin(), labelled.end(), e.device) == labelled.end()) {
      labelled.push_back(e.device);
      o.boxes.push_back(DeviceLabelBox(font, p, e.device, s));
    }
  }
  return o;
}

double ScaleBarLength(double extent_m) {
  const double cm = 0.2 * extent_m * 100;
  const double d = std::pow(10.0, std::floor(std::log10(cm)));
  double best = d;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * d <= cm) best = m * d;
  }
  return best / 100;
}

namespace {
std::string ScaleBarLabel(double length_m) {
  return FormatTick(length_m * 100, length_m * 100 < 1 ? 0.1 : 1) + " cm";
}
double ScaleBarPad() { return 6; }
double ScaleBarThickness(const Style& s) { return std::max(4.0, s.tick_px * 0.3); }
}  // namespace

Vec2 ScaleBarSize(FontAtlas& font, double length_m, double px_per_m, const Style& s) {
  const double bar = length_m * px_per_m;
  const double label_w = font.Measure(ScaleBarLabel(length_m), s.tick_px).width;
  const TextExtent m = font.LineMetrics(s.tick_px);
  return {std::ceil(std::max(bar, label_w) + 2 * ScaleBarPad()),
          std::ceil(ScaleBarThickness(s) + 3 + m.ascent + m.descent + 2 * ScaleBarPad())};
}

std::vector<ElectrodeRole> LegendRoles(const SliceScene& scene) {
  std::vector<ElectrodeRole> roles;
  for (ElectrodeRole r : {ElectrodeRole::kEmitter, ElectrodeRole::kReceiver}) {
    for (const ElectrodeMark& e : scene.electrodes) {
      if (e.role == r) {
        roles.push_back(r);
        break;
      }
    }
  }
  return roles;
}

Vec2 LegendSize(FontAtlas& font, const std::vector<ElectrodeRole>& roles, const Style& s) {
  if (roles.empty()) return {0, 0};
  const double r = ElectrodeRadius(s);
  double w = 0;
  for (ElectrodeRole role : roles) {
    if (w > 0) w += s.tick_px;  // gap between entries
    w += 2 * (r + 1.5) + 4 + font.Measure(RoleName(role), s.tick_px).width;
  }
  const TextExtent m = font.LineMetrics(s.tick_px);
  return {std::ceil(w), std::ceil(std::max(2 * (r + 1.5), m.ascent + m.descent))};
}

void DrawBodies(Canvas& c, const FieldMapLayout& L, const SliceScene& scene, const Style& s) {
  for (const BodySection& b : scene.bodies) {
    if (b.outline.size() < 3) {
      throw InputError("body '" + b.name + "': cross-section outline has " +
                       std::to_string(b.outline.size()) + " points; need >= 3");
    }
    const std::vector<Vec2> px = BodyPixels(L, b);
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
  const double r = ElectrodeRadius(s);
  for (const ElectrodeMark& e : scene.electrodes) {
    DrawMarker(c, L.ToPixel(e.position[0], e.position[1]), r, e.sign, e.role);
  }
  // Labels after all markers so that no marker covers a label; one label per device at its
  // first electrode, placed above-right.
  std::vector<std::string> done;
  for (const ElectrodeMark& e : scene.electrodes) {
    if (e.device.empty() || std::find(done.begin(), done.end(), e.device) != done.end()) continue;
    done.push_back(e.device);
    const Vec2 p = L.ToPixel(e.position[0], e.position[1]);
    HaloText(c, p.x + r + 3, p.y - r - 1, e.device, s.tick_px, Ink(), Color::Hex(0xffffff),
             HAlign::kLeft, VAlign::kBottom);
  }
}

void DrawScaleBar(Canvas& c, const FieldMapLayout& L, const Style& s) {
  if (!L.scale_bar) return;
  const PixelBox& b = *L.scale_bar;
  const double px_per_m = (L.plot_x1 - L.plot_x0) / (L.u1 - L.u0);
  const double bar = L.scale_bar_length * px_per_m;
  const double pad = ScaleBarPad(), h = ScaleBarThickness(s);
  if (L.scale_bar_inside) c.FillRect(b.x0, b.y0, b.x1, b.y1, Color{1, 1, 1, 0.8f});
  const double xm = std::round(0.5 * (b.x0 + b.x1));
  c.FillRect(std::round(xm - 0.5 * bar), b.y1 - pad - h, std::round(xm - 0.5 * bar) + bar,
             b.y1 - pad, Ink());
  c.Text(xm, b.y1 - pad - h - 3, ScaleBarLabel(L.scale_bar_length), s.tick_px, Ink(),
         HAlign::kCenter, VAlign::kBottom);
}

void DrawElectrodeLegend(Canvas& c, const FieldMapLayout& L, const SliceScene& scene,
                         const Style& s) {
  if (!L.legend) return;
  const double r = ElectrodeRadius(s);
  double x = L.legend->x0;
  const double y = 0.5 * (L.legend->y0 + L.legend->y1);
  for (ElectrodeRole role : LegendRoles(scene)) {
    DrawMarker(c, {x + r + 1.5, y}, r, +1, role);
    x += 2 * (r + 1.5) + 4;
    const std::string name = RoleName(role);
    c.Text(x, y, name, s.tick_px, Ink(), HAlign::kLeft, VAlign::kMiddle);
    x += c.MeasureText(name, s.tick_px).width + s.tick_px;
  }
}

}  // namespace shoal::render::internal
