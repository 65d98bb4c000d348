#pragma once
/// A perspective 3D view of the tank: glass-like tank box, shaded bodies (boxes, spheres,
/// capsules, cylinders with lighting), electrodes, and semi-transparent colour-mapped field
/// slices, with a colour bar — a setup at a glance.

#include <optional>
#include <string>
#include <vector>

#include "render/color_scale.h"
#include "render/image.h"
#include "render/plot_common.h"
#include "render/quantity.h"
#include "render/renderer.h"
#include "render/scalar_field.h"
#include "render/scene.h"

namespace shoal::render {

/// A field slice placed in 3D: `field` (from ExtractSlice) lies in the plane `axis` =
/// `coordinate` [m].
struct PlacedSlice {
  ScalarField2D field;
  SliceAxis axis = SliceAxis::kZ;
  double coordinate = 0;
};

/// Options of RenderSceneView.
struct SceneViewOptions {
  PlotFrameOptions frame;
  Quantity quantity = Quantity::kPotential;  ///< what the slices show
  std::optional<ScaleKind> scale;            ///< default: Info(quantity).default_scale
  double slice_alpha = 0.72;                 ///< opacity of the slices (0, 1]
  double azimuth_deg = -58;                  ///< camera direction around the vertical axis
  double elevation_deg = 30;                 ///< camera height angle above the horizontal
  double fov_deg = 32;                       ///< vertical field of view
  bool labels = true;                        ///< body names and device labels
};

/// Renders the view. The colour scale is fitted over all slices together. Throws InputError
/// for a malformed slice or body, slice_alpha outside (0, 1], or elevation outside (-90, 90).
Image RenderSceneView(Renderer& renderer, const Scene3D& scene,
                      const std::vector<PlacedSlice>& slices, const SceneViewOptions& options);

}  // namespace shoal::render
