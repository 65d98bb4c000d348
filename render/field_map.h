#pragma once
/// 2D field maps: a colour-mapped slice of phi, |E|, |J| or a difference, with colour bar,
/// isolines at round values, optional E arrows, tank outline, body cross-sections (AUVs filled,
/// obstacles outlined and hatched), electrodes (+/−, labelled), scale bar and title.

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
  int width = 1024, height = 768;  ///< picture size [px]
  Quantity quantity = Quantity::kPotential;
  std::optional<ScaleKind> scale;  ///< default: Info(quantity).default_scale
  std::optional<double> vmin, vmax;  ///< explicit colour range (give both, or neither to fit)
  std::optional<double> linthresh;   ///< symlog linear threshold; default vmax / 10^decades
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
  bool scale_bar = true;      ///< a scale bar in cm
  std::string title;          ///< default: "<scene> — <symbol> <title>, t = <time> s"
  std::string subtitle;       ///< e.g. "slice z = 0.150 m"
};

/// Where the map's parts land in the picture [px, top-left origin].
struct FieldMapLayout {
  double plot_x0, plot_y0, plot_x1, plot_y1;  ///< the field's grid extent
  double bar_x0, bar_y0, bar_x1, bar_y1;      ///< the colour bar
  double u0, v0, u1, v1;                      ///< world extent shown [m]
  double title_y;                             ///< top of the title
  int font_px;                                ///< tick-label font size [px]
  int title_px;                               ///< title font size [px]
  /// Pixel position of the world point (u, v) [m].
  Vec2 ToPixel(double u, double v) const;
};

/// The layout of a map of `field` (equal scaling in u and v). Throws InputError when the
/// picture is too small (< 200 x 150 px).
FieldMapLayout ComputeFieldMapLayout(const ScalarField2D& field, const FieldMapOptions& options);

/// The colour scale a map of `field` uses with `options` (fitted unless vmin/vmax are given).
/// Throws InputError for an invalid explicit range.
ColorScale FieldMapScale(const ScalarField2D& field, const FieldMapOptions& options);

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
