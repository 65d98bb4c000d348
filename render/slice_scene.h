#pragma once
/// What a 2D field map draws on top of the field: tank outline, body cross-sections and
/// electrodes, all in the slice's (u, v) world coordinates [m].

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "render/scalar_field.h"
#include "render/scene.h"

namespace shoal::render {

/// A body cut by the slice plane: a closed outline (simple polygon, >= 3 points) [m].
struct BodySection {
  std::string name;
  BodyKind kind = BodyKind::kAuv;
  std::vector<std::array<double, 2>> outline;
};

/// An electrode marker in the slice plane.
struct ElectrodeMark {
  std::array<double, 2> position{0, 0};  ///< (u, v) [m]
  int sign = +1;                         ///< +1 draws "+", -1 draws "−"
  std::string device;                    ///< label drawn next to the marker
  ElectrodeRole role = ElectrodeRole::kEmitter;  ///< emitters: discs; receivers: squares
};

/// The 2D overlay of a field map.
struct SliceScene {
  std::string name;  ///< scene name (title, PNG metadata)
  double time = 0;   ///< simulation time [s]
  std::array<double, 2> tank_lo{0, 0}, tank_hi{1, 1};  ///< tank outline in (u, v) [m]
  std::vector<BodySection> bodies;
  std::vector<ElectrodeMark> electrodes;
};

/// The cross-section of `body` with the plane `axis` = `coordinate`, as a convex polygon of
/// `segments` points in the plane's (u, v) coordinates (same axis order as ExtractSlice), or
/// nullopt when the plane misses the body. Exact for boxes (plane-box polygon) and spheres
/// (circle); cylinders and capsules are traced by bisection along rays (error < 1e-6 m).
std::optional<BodySection> CrossSection(const Body3D& body, SliceAxis axis, double coordinate,
                                        int segments = 64);

/// The overlay of a slice through a 3D scene: tank rectangle, cross-sections of all bodies the
/// plane cuts, and the electrodes within `electrode_distance` [m] of the plane (projected).
/// Throws InputError when the plane is outside the tank.
SliceScene MakeSliceScene(const Scene3D& scene, SliceAxis axis, double coordinate,
                          double electrode_distance);

}  // namespace shoal::render
