#pragma once
// What a field map draws over the field: bodies, electrode markers and their device labels,
// the electrode legend and the scale bar, plus the pixel boxes these occupy (for placing the
// scale bar where it covers nothing).
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/field_map.h"
#include "render/font_atlas.h"
#include "render/internal/axes.h"
#include "render/slice_scene.h"

namespace shoal::render::internal {

// Marker colours: emitters red (+) / blue (−) discs, receivers amber squares (Okabe-Ito
// orange, distinct from both ends of the RdBu and viridis maps' hues).
inline Color EmitterPlusColor() { return Color::Hex(0xc0392b); }
inline Color EmitterMinusColor() { return Color::Hex(0x1f4e9c); }
inline Color ReceiverColor() { return Color::Hex(0xe69f00); }

// The style of a map drawn with `o` (text sizes from the picture's largest size).
Style MapStyle(const FieldMapOptions& o);
// The colour bar's title, e.g. "φ [V]" or, for unit-current maps, "φ [V] at 1 A".
std::string MapColorBarTitle(const FieldMapOptions& o);
// The lines under the title: subtitle, caption, the unit-current note (empty ones skipped).
std::vector<std::string> MapSublines(const FieldMapOptions& o);

// Radius of an electrode marker (disc radius, square half side) [px].
double ElectrodeRadius(const Style& s);

// Body outline in pixels.
std::vector<Vec2> BodyPixels(const FieldMapLayout& L, const BodySection& b);

// Boxes of everything the scale bar must not cover: bodies (bounding boxes are not used:
// see BoxTouchesOverlay), electrode markers and device labels.
struct OverlayShapes {
  std::vector<std::vector<Vec2>> bodies;  // outlines [px]
  std::vector<PixelBox> boxes;            // markers and labels [px]
};
OverlayShapes MapOverlayShapes(FontAtlas& font, const FieldMapLayout& L, const SliceScene& scene,
                               const Style& s);
// True when `box` overlaps a body outline (polygon-rectangle test, `margin` px around the
// box) or one of the boxes.
bool BoxTouchesOverlay(const PixelBox& box, const OverlayShapes& shapes, double margin);

// The device label of an electrode marker at `p`: above-right of the marker.
PixelBox DeviceLabelBox(FontAtlas& font, Vec2 p, const std::string& device, const Style& s);

// Scale bar: its length [m] for a map `extent_m` wide (a round number of cm near 20 %), and
// the size of its box [px] (bar, label, padding) at `px_per_m`.
double ScaleBarLength(double extent_m);
Vec2 ScaleBarSize(FontAtlas& font, double length_m, double px_per_m, const Style& s);

// Legend entries (one per electrode role present) and the legend's size [px].
std::vector<ElectrodeRole> LegendRoles(const SliceScene& scene);
Vec2 LegendSize(FontAtlas& font, const std::vector<ElectrodeRole>& roles, const Style& s);

void DrawBodies(Canvas& c, const FieldMapLayout& L, const SliceScene& scene, const Style& s);
void DrawElectrodes(Canvas& c, const FieldMapLayout& L, const SliceScene& scene, const Style& s);
void DrawScaleBar(Canvas& c, const FieldMapLayout& L, const Style& s);
void DrawElectrodeLegend(Canvas& c, const FieldMapLayout& L, const SliceScene& scene,
                         const Style& s);

}  // namespace shoal::render::internal
