// ComputeFieldMapLayout: margins measured from the text they hold (axis and colour-bar labels,
// title lines), the map as large as the picture allows at the slice's aspect, the picture cut
// to the map when its height is automatic, and the scale bar and legend placed where they
// cover nothing.
#include <algorithm>
#include <cmath>
#include <optional>

#include "common/error.h"
#include "render/field_map.h"
#include "render/internal/axes.h"
#include "render/internal/colorbar.h"
#include "render/internal/map_overlay.h"

namespace shoal::render {
using internal::Style;

bool PixelBox::Intersects(const PixelBox& b) const {
  return x0 < b.x1 && b.x0 < x1 && y0 < b.y1 && b.y0 < y1;
}

Vec2 FieldMapLayout::ToPixel(double u, double v) const {
  return {plot_x0 + (u - u0) / (u1 - u0) * (plot_x1 - plot_x0),
          plot_y1 - (v - v0) / (v1 - v0) * (plot_y1 - plot_y0)};
}

FieldMapLayout ComputeFieldMapLayout(Renderer& renderer, const ScalarField2D& f,
                                     const SliceScene& scene, const FieldMapOptions& o) {
  if (o.width < 200 || o.width > 8192 || (o.height != 0 && (o.height < 150 || o.height > 8192))) {
    throw InputError("field map size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " px: need width in [200, 8192] and height 0 (automatic) or in [150, 8192]");
  }
  ValidateField(f, "field map");
  const bool fit = o.height == 0;
  const int max_w = o.width, max_h = fit ? o.width : o.height;
  const Style s = internal::MapStyle(o);
  FontAtlas& font = renderer.font();
  const ColorScale scale = FieldMapScale(f, o);
  const std::string bar_title = internal::MapColorBarTitle(o);
  const std::string title = o.title.empty() ? DefaultFieldMapTitle(scene, o) : o.title;
  const std::vector<std::string> sublines = internal::MapSublines(o);

  FieldMapLayout L{};
  L.u0 = f.x0;
  L.v0 = f.y0;
  L.u1 = f.x1();
  L.v1 = f.y1();
  L.font_px = s.tick_px;
  L.title_px = s.title_px;
  const double wu = L.u1 - L.u0, hv = L.v1 - L.v0;
  const double edge = s.edge();
  const double bar_gap = std::round(s.tick_px * 1.2), bar_w = std::round(s.tick_px * 1.4);

  // Fixed parts of the margins.
  const double top = edge + internal::TitleHeight(s, title, sublines) + std::round(s.tick_px * 0.6);
  const double x_axis = o.axes ? internal::XAxisHeight(font, s, true) : 0.0;
  const double notes = internal::ColorBarNotesHeight(scale, s);
  double note_w = 0;
  for (const std::string& n : internal::ColorBarNotes(scale)) {
    note_w = std::max(note_w, font.Measure(n, internal::ColorBarNotePx(s)).width);
  }
  // Legend of the electrode markers: on the x label's row (right) if it fits there, else in a
  // footer row below the axis; the scale bar goes to the footer's left when no corner is free.
  const std::vector<ElectrodeRole> roles =
      o.legend ? internal::LegendRoles(scene) : std::vector<ElectrodeRole>{};
  const Vec2 legend = internal::LegendSize(font, roles, s);

  // The scale bar's box in the first corner of a w x h map (bottom-left, bottom-right,
  // top-left, top-right; map pixels from its top-left corner) where it touches no body,
  // electrode marker or label; none when every corner is taken.
  const double inset = std::round(s.tick_px * 0.6);
  const double bar_len = internal::ScaleBarLength(wu);
  auto free_corner = [&](double w, double h, double k) -> std::optional<PixelBox> {
    FieldMapLayout map = L;
    map.plot_x0 = 0;
    map.plot_y0 = 0;
    map.plot_x1 = w;
    map.plot_y1 = h;
    const internal::OverlayShapes shapes = internal::MapOverlayShapes(font, map, scene, s);
    const Vec2 size = internal::ScaleBarSize(font, bar_len, k, s);
    const double xs[2] = {inset, w - inset - size.x}, ys[2] = {h - inset - size.y, inset};
    for (int corner = 0; corner < 4; ++corner) {
      const PixelBox box{xs[corner % 2], ys[corner / 2], xs[corner % 2] + size.x,
                         ys[corner / 2] + size.y};
      if (box.x0 < 0 || box.y0 < 0 || box.x1 > w || box.y1 > h) continue;
      if (!internal::BoxTouchesOverlay(box, shapes, 2.0)) return box;
    }
    return std::nullopt;
  };

  // The map's size depends on the margins, the y-axis and colour-bar label widths on the map's
  // height: iterate until the margins hold what the map's labels need.
  double left = 0, right = 0, bottom = 0, w = 0, h = 0, k = 0;
  double footer = 0;
  bool footer_legend = false;
  std::optional<PixelBox> corner;  // the scale bar's free corner (map pixels)
  const std::string ulabel = f.u_label + " [m]", vlabel = f.v_label + " [m]";
  const double xlabel_w = font.Measure(ulabel, s.label_px).width;
  double h_est = max_h - top - x_axis - edge;
  for (int pass = 0; pass < 4; ++pass) {
    left = edge + (o.axes ? internal::YAxisWidth(font, s, L.v0, L.v1, h_est, vlabel) : 0.0);
    right = bar_gap + bar_w +
            std::max(internal::ColorBarLabelWidth(font, scale, h_est, bar_title, s), note_w - bar_w) +
            edge;
    bottom = std::max(x_axis, notes) + footer + edge;
    const double aw = max_w - left - right, ah = max_h - top - bottom;
    if (aw < 40 || ah < 30) {
      throw InputError("field map size " + std::to_string(o.width) + "x" +
                       std::to_string(o.height) + " px: too small for its labels");
    }
    k = std::min(aw / wu, ah / hv);  // px per metre
    w = std::floor(wu * k);
    h = std::floor(hv * k);
    // Footer: needed when the legend does not fit right of the centred x label, or when the
    // scale bar finds no free corner.
    footer_legend = !roles.empty() && (!o.axes || legend.x > 0.5 * (w - xlabel_w) - s.tick_px);
    double need = footer_legend ? legend.y + 4 : 0.0;
    if (o.scale_bar) {
      corner = free_corner(w, h, k);
      if (!corner) need = std::max(need, internal::ScaleBarSize(font, bar_len, k, s).y + 4);
    }
    const double new_h = h;
    if (need == footer && std::fabs(new_h - h_est) < 0.5) break;
    footer = need;
    h_est = new_h;
  }

  // Picture size: cut to the map when automatic (but wide enough for the title lines).
  double text_w = font.Measure(title, s.title_px).width;
  for (const std::string& line : sublines) {
    if (!line.empty()) text_w = std::max(text_w, font.Measure(line, s.tick_px).width);
  }
  double W = max_w, H = max_h;
  if (fit) {
    W = std::min<double>(max_w, std::max(left + w + right, std::ceil(text_w + 2 * edge)));
    H = std::min<double>(max_h, top + h + bottom);
  }
  L.width = static_cast<int>(W);
  L.height = static_cast<int>(H);
  const double aw = W - left - right, ah = H - top - bottom;
  L.plot_x0 = std::round(left + 0.5 * (aw - w));
  L.plot_y0 = std::round(top + 0.5 * (ah - h));
  L.plot_x1 = L.plot_x0 + w;
  L.plot_y1 = L.plot_y0 + h;
  L.title_y = std::round(L.plot_y0 - (top - edge));
  L.bar_x0 = L.plot_x1 + bar_gap;
  L.bar_x1 = L.bar_x0 + bar_w;
  L.bar_y0 = L.plot_y0;
  L.bar_y1 = L.plot_y1;

  // The scale bar: in its free corner, else in the footer at the left.
  const double below_axis = L.plot_y1 + std::max(x_axis, notes);
  if (o.scale_bar) {
    L.scale_bar_length = bar_len;
    const Vec2 size = internal::ScaleBarSize(font, bar_len, k, s);
    if (corner) {
      L.scale_bar = PixelBox{L.plot_x0 + corner->x0, L.plot_y0 + corner->y0, L.plot_x0 + corner->x1,
                             L.plot_y0 + corner->y1};
      L.scale_bar_inside = true;
    } else {
      L.scale_bar = PixelBox{L.plot_x0, below_axis + 2, L.plot_x0 + size.x, below_axis + 2 + size.y};
    }
  }
  if (!roles.empty()) {
    double y0;
    if (footer_legend) {
      // Beside an outside scale bar: centred on its height.
      const bool bar_below = L.scale_bar && !L.scale_bar_inside;
      y0 = below_axis + 2 + (bar_below ? 0.5 * (L.scale_bar->y1 - L.scale_bar->y0 - legend.y) : 0.0);
    } else {
      // On the x label's row: the label's top is tick_len + 1.5 tick_px + 6 below the plot.
      const TextExtent m = font.LineMetrics(s.label_px);
      y0 = L.plot_y1 + s.tick_len() + s.tick_px * 1.5 + 6 + 0.5 * (m.ascent + m.descent - legend.y);
    }
    L.legend = PixelBox{L.plot_x1 - legend.x, std::round(y0), L.plot_x1, std::round(y0) + legend.y};
  }
  return L;
}

}  // namespace shoal::render
