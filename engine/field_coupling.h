#pragma once
/// The field side of the coupled loop: when to re-solve, the solve itself (bodies rasterised
/// at their poses, electrodes placed from the body frame into the world, one transfer solve
/// over every present emitter), the link matrices it gives (engine/coupling.h) and their
/// interpolation in time between two solves, and the fields of the drive at an instant (for
/// maps and the VTK output).
///
/// Re-solve rule (`field.resolve_distance`, `field.resolve_every`): at the end of a physics
/// step, if any body moved more than resolve_distance since the last solve (translation plus
/// rotation times its bounding radius), or resolve_every steps passed, or the geometry or an
/// electrode's contact changed (an event), or it is the last step or a map is due.

#include <memory>
#include <vector>

#include "engine/model.h"
#include "engine/recorder.h"
#include "engine/run_observer.h"
#include "engine/state.h"
#include "engine/workspace.h"
#include "field/field_solver.h"

namespace shoal::engine {

/// The field solver of the model's grid with water conductivity `sigma` [S/m].
std::unique_ptr<field::FieldSolver> MakeFieldSolver(const Model& m, double sigma);

/// Rebuilds the field solver after the water conductivity changed (a `set` event on the tank);
/// the next solve sets it up from scratch.
void RebuildFieldSolver(const Model& m, State* s, Workspace* ws, Recorder* rec);

/// Has any body moved more than `field.resolve_distance` since the last solve?
bool GeometryMoved(const Model& m, const State& s);

/// Re-rasterises the bodies at their current poses and re-solves at time `t`; the links
/// become s->field.next (s->field.prev is left to the caller), the couplings are recorded.
/// Throws NumericalError / InputError (an electrode left the water) from the solver.
void SolveField(const Model& m, double t, State* s, Workspace* ws, Recorder* rec);

/// s->field.now = the links at `t`: interpolated between the last two solves
/// (`field.interpolate`), or the older one held.
void LinksAt(const Model& m, double t, State* s);

/// The small-signal gains g (devices x devices, receiver x emitter) of s->field.now.
Eigen::MatrixXd CurrentGains(const Model& m, const State& s);

/// Chain scales of every device from its current parameters (for the gains).
std::vector<ChainScales> CurrentScales(const Model& m, const State& s);

/// The present electrode pairs of device `i` at the bodies' current poses.
field::ElectrodePair PlaceEmitter(const Model& m, const State& s, int i);
field::ElectrodePair PlaceReceiver(const Model& m, const State& s, int i);
/// Is device `i` in the water (world-fixed, or its body is present)?
bool DevicePresent(const Model& m, const State& s, int i);

/// The fields of the drive at time `t` on the last solve's geometry: every emitter with the
/// current it carries then. If all emitters are silent at `t`, each carries the current of a
/// full-scale DAC drive (its dac_voltage over its self-resistance; current mode: its
/// amplitude), and `*full_scale` is set, so that a map shows the geometry's field at the
/// strength the hardware can give rather than zero. Requires at least one present emitter.
field::CellFields DriveFields(const Model& m, State* s, Workspace* ws, double t, bool* full_scale);

/// Fills `snapshot` (time, reason, grid, map, shapes, electrodes, fields) at `t`; the fields
/// pointed to live in `storage` (and `units` for per-device unit fields).
void MakeSnapshot(const Model& m,
                  State* s,
                  Workspace* ws,
                  double t,
                  const char* reason,
                  field::CellFields* storage,
                  std::vector<field::CellFields>* units,
                  FieldSnapshot* snapshot);

}  // namespace shoal::engine
