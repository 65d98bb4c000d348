#pragma once
/// 2D field maps: a colour-mapped slice of phi, |E|, |J| or a difference, with colour bar,
/// isolines at round values, optional E arrows, tank outline, body cross-sections (AUVs filled,
/// obstacles outlined and hatched), electrodes (emitters as discs, receivers as squares, +/−,
/// labelled, with a legend), scale bar and title.

#include <filesystem>
#include <optional>
#include <string>

#include "render/canvas.h"
#include "render/color_scale.h"
#include "render/image.h"
#include "render/png_io.h"
#include "render/quantity.h"
#include "render/renderer.h"
#include "render/scalar_field.h"
#include "render/slice_scene.h"

namespace shoal::render {

/// What a field map shows and how.
struct FieldMapOptions {
  int width = 1024;  ///< picture width [px] (>= 200)
  /// Picture height [px]. 0 (default): as tall as the map needs at this width, so that the
  /// picture holds no blank rows (a slice taller than wide: at most `width` tall and narrower
  /// than `width` instead). Otherwise (>= 150) exactly this tall, the map as large as fits
  /// and centred, the title just above it.
  int height = 0;
  Quantity quantity = Quantity::kPotential;
  /// One fixed colour scale, e.g. CommonColorScale over all maps of a run (render/
  /// color_range.h) so that equal colours mean equal values across the maps. Overrides scale,
  /// vmin, vmax, linthresh and symmetric.
  std::optional<ColorScale> color_scale;
  std::optional<ScaleKind> scale;  ///< default: Info(quantity).default_scale
  std::optional<double> vmin, vmax;  ///< explicit colour range (give both, or neither to fit)
  std::optional<double> linthresh;   ///< symlog linear threshold; default vmax / 10^decades
  /// Colour range symmetric about 0: a fitted range becomes [-m, m] with m = max |v| (default
  /// for Info(quantity).is_signed: potentials and differences; fitted symlog is always
  /// symmetric); an explicit vmin/vmax becomes [-m, m] with m = max(|vmin|, |vmax|) only when
  /// this is set to true.
  std::optional<bool> symmetric;
  int decades = 3;                   ///< decades shown by fitted log / symlog scales
  std::optional<ColormapKind> colormap;  ///< default: Info(quantity).colormap
  bool smooth = true;         ///< bilinear between cell centres (false: flat cells)
  bool isolines = true;       ///< isolines at the scale's round levels
  int isoline_target = 10;    ///< about this many isolines for a linear scale
  bool arrows = false;        ///< E direction arrows (needs `arrow_field` or a potential map)
  int arrow_spacing = 40;     ///< arrow lattice spacing [px]
  bool field_lines = false;   ///< E field lines from each "+" electrode (same E source as arrows)
  int lines_per_electrode = 16;  ///< field lines started around each "+" electrode
  bool axes = true;           ///< tick marks and labels in metres
  /// A scale bar in cm, in the first corner of the map (bottom-left, bottom-right, top-left,
  /// top-right) where it covers no body, electrode or label; below the map when none is free.
  bool scale_bar = true;
  bool legend = true;         ///< legend of the electrode markers (emitter / receiver), below the map
  /// The field is that of 1 A in every emitter (a geometry map, not the run's drive): a line
  /// under the title says "unit current: 1 A per emitter" and the colour bar reads
  /// "φ [V] at 1 A".
  bool unit_current = false;
  std::string title;          ///< default: "<scene> — <title> <symbol> [<unit>], t = <time> s"
  std::string subtitle;       ///< second line, e.g. "slice z = 0.150 m"
  std::string caption;        ///< third line, any note on what is shown
};

/// A rectangle in pixels (top-left origin, x1 > x0, y1 > y0).
struct PixelBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  /// True when the boxes overlap (touching edges do not count).
  bool Intersects(const PixelBox& other) const;
};

/// Where the map's parts land in the picture [px, top-left origin].
struct FieldMapLayout {
  int width = 0, height = 0;                  ///< picture size
  double plot_x0, plot_y0, plot_x1, plot_y1;  ///< the field's grid extent
  double bar_x0, bar_y0, bar_x1, bar_y1;      ///< the colour bar
  double u0, v0, u1, v1;                      ///< world extent shown [m]
  double title_y;                             ///< top of the title
  int font_px;                                ///< tick-label font size [px]
  int title_px;                               ///< title font size [px]
  std::optional<PixelBox> scale_bar;          ///< scale bar with its label (when drawn)
  bool scale_bar_inside = false;              ///< in a free corner of the map (else below it)
  double scale_bar_length = 0;                ///< [m]
  std::optional<PixelBox> legend;             ///< electrode legend (when drawn)
  /// Pixel position of the world point (u, v) [m].
  Vec2 ToPixel(double u, double v) const;
};

/// The layout of a map of `field` with the overlay `scene` (equal scaling in u and v; text
/// measured with the renderer's font). Throws InputError when the picture is too small
/// (width < 200, or a given height < 150) or the options are invalid.
FieldMapLayout ComputeFieldMapLayout(Renderer& renderer, const ScalarField2D& field,
                                     const SliceScene& scene, const FieldMapOptions& options);

/// The colour scale a map of `field` uses with `options`: color_scale when given, else the
/// explicit vmin/vmax, else fitted to the field. Throws InputError for an invalid range.
ColorScale FieldMapScale(const ScalarField2D& field, const FieldMapOptions& options);

/// The title a map gets when `options.title` is empty: scene name, quantity with symbol and
/// unit, and time, e.g. "tank — potential φ [V], t = 1.250 s".
std::string DefaultFieldMapTitle(const SliceScene& scene, const FieldMapOptions& options);

/// Renders the map. `arrow_field` (same grid as `field`) gives the arrows and field lines;
/// when null, a potential map uses -grad(phi). Throws InputError for a malformed
/// field, an invalid range, or arrows requested on a non-potential map without a field.
Image RenderFieldMap(Renderer& renderer, const ScalarField2D& field, const SliceScene& scene,
                     const FieldMapOptions& options, const VectorField2D* arrow_field = nullptr);

/// PNG metadata of a field map: scene, time, quantity, shoal version.
PngMetadata FieldMapMetadata(const SliceScene& scene, const FieldMapOptions& options);

/// RenderFieldMap, then WritePng atomically with FieldMapMetadata.
void WriteFieldMapPng(Renderer& renderer, const std::filesystem::path& path,
                      const ScalarField2D& field, const SliceScene& scene,
                      const FieldMapOptions& options, const VectorField2D* arrow_field = nullptr);

}  // namespace shoal::render
