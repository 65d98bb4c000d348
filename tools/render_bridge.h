#pragma once
/// Conversions from the engine's field snapshots (engine/run_observer.h) to render's plain
/// structs (render/scene.h, render/scalar_field.h), shared by the `shoal` commands that draw
/// fields (`render`, `run`). Snapshot pointers are valid only during the observer call, so
/// everything here copies: a SnapshotFrame outlives the run.

#include <string>

#include "engine/run_observer.h"
#include "engine/scene_spec.h"
#include "field/field_solver.h"
#include "field/grid.h"
#include "field/shape.h"
#include "render/quantity.h"
#include "render/scalar_field.h"
#include "render/scene.h"
#include "render/slice_scene.h"

namespace shoal::tools {

/// The field-side shape as a render body. Field capsules/cylinders lie along body z, render's
/// along body x: the rotation is turned so that the drawn axis matches.
render::Body3D ToRenderBody(const field::Shape& shape, render::BodyKind kind);

/// Tank box, bodies (AUV or obstacle, from `scene`) and electrodes of a snapshot, at its time.
render::Scene3D ToRenderScene(const engine::SceneSpec& scene,
                              const engine::FieldSnapshot& snapshot);

/// The scalar cell array `quantity` of `fields` on `grid` (phi [V], |E| [V/m] or |J| [A/m^2];
/// a difference quantity gives its base quantity). Cells dropped from the system (insulators,
/// sealed pockets: `active` = 0) are NaN so that maps mask them. 2D grids give nz = 1 with
/// dz = the sheet depth (not a valid render 3D field: use SheetField).
render::ScalarField3D ToScalarField3D(const field::Grid& grid, const field::CellFields& fields,
                                      const std::vector<uint8_t>& active,
                                      render::Quantity quantity);

/// One Cartesian component (0 = x, 1 = y, 2 = z) of E on the grid, NaN in dropped cells.
render::ScalarField3D ToComponentField3D(const field::Grid& grid, const field::CellFields& fields,
                                         const std::vector<uint8_t>& active, int component);

/// The single layer of a 2D (sheet) grid's field as a 2D field on (x, y).
render::ScalarField2D SheetField(const render::ScalarField3D& sheet);

/// A copy of what a picture of one snapshot needs: scalar field, in-plane E components and the
/// 3D scene.
struct SnapshotFrame {
  double time = 0.0;             ///< [s]
  bool is_2d = false;            ///< a depth-averaged sheet (nz = 1)
  double sheet_z = 0.0;          ///< 2D: world z of the sheet's mid-plane [m]
  double cell_size = 0.0;        ///< [m]
  render::ScalarField3D value;   ///< the chosen quantity
  render::ScalarField3D e[3];    ///< E_x, E_y, E_z [V/m]
  render::Scene3D scene;
};

/// Copies `snapshot` into a frame showing `quantity` (superposed drive fields).
SnapshotFrame CaptureFrame(const engine::SceneSpec& scene, const engine::FieldSnapshot& snapshot,
                           render::Quantity quantity);

/// A slice of a frame, ready for RenderFieldMap: the scalar field, its in-plane E (for arrows)
/// and the overlay. 3D frames are cut at `axis` = `coordinate` (InputError naming the allowed
/// range when outside the tank); 2D frames only have the sheet (axis must be z; the coordinate
/// is ignored).
struct FrameSlice {
  render::ScalarField2D field;
  render::VectorField2D e_in_plane;
  render::SliceScene overlay;
  render::SliceAxis axis = render::SliceAxis::kZ;
  double coordinate = 0.0;  ///< [m] world coordinate of the plane
};
FrameSlice SliceFrame(const SnapshotFrame& frame, render::SliceAxis axis, double coordinate);

}  // namespace shoal::tools
